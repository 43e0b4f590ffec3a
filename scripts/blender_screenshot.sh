#!/usr/bin/env bash
# scripts/blender_screenshot.sh: the screenshots of the wisp add-on that
# docs/blender.md shows, taken from a real, windowed Blender.
#
#   bash scripts/blender_screenshot.sh [OUT_DIR]    (default docs/images)
#
# Headless Blender (blender -b) draws no panels, so this starts Debian's
# Blender with a window on an X server without a display (Xvfb), drawing
# through Mesa's software OpenGL (llvmpipe).  scripts/blender_screenshot.py,
# run inside it, enables the add-on from blender_addon/, adds a wisp Cloud,
# lays out the screen, waits for the live bake and the Cycles viewport render,
# and saves the window.  This script then cuts out
#   OUT_DIR/blender_panel.png     the Properties editor with the wisp panel
#                                 (cut in two columns so it fits a page)
#   OUT_DIR/blender_viewport.png  the 3D viewport showing the cloud
# and reduces them to a 256-colour palette (pngquant).
#
# It builds nothing: the library comes from WISP_LIBRARY, or else
# build/native/libwisp.so.  It installs the Debian packages it needs when
# they are missing (as scripts/dev.sh does).  WISP_SHOT_SETTLE sets the
# seconds the viewport render gets after the bake lands (default 90).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
out=${1:-$root/docs/images}
lib=${WISP_LIBRARY:-$root/build/native/libwisp.so}
settle=${WISP_SHOT_SETTLE:-90}
W=1400 H=1960  # tall enough for the whole wisp panel at Blender's 1x UI scale

packages=(
  blender          # the add-on's host
  xvfb xauth       # an X server without a display, and xvfb-run's cookie
  libgl1-mesa-dri  # Mesa's software OpenGL (llvmpipe) for Blender's window
  imagemagick      # cropping and joining the screenshot
  pngquant         # palette reduction: the PNGs stay small
  python3 python3-numpy  # finding where to cut the panel in two
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "blender_screenshot: installing Debian packages: ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ ! -e "$lib" ]; then
  echo "blender_screenshot: no wisp library at $lib: build first (bash scripts/dev.sh build) or set WISP_LIBRARY" >&2
  exit 2
fi
lib=$(readlink -f "$lib")
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "blender_screenshot: Blender ${W}x${H} under Xvfb, library $lib" >&2
# --enable-event-simulate: the driver moves the pointer itself (Xvfb has no
# mouse), which screen.area_move needs; it also keeps stray input out.
WISP_LIBRARY=$lib LIBGL_ALWAYS_SOFTWARE=1 timeout 600 \
  xvfb-run -a -s "-screen 0 ${W}x${H}x24" \
  blender --factory-startup --enable-event-simulate --window-geometry 0 0 $W $H \
  --python "$root/scripts/blender_screenshot.py" -- "$tmp/window.png" --settle "$settle" \
  >"$tmp/blender.log" 2>&1 || { cat "$tmp/blender.log" >&2; echo "blender_screenshot: Blender failed" >&2; exit 1; }
grep "^blender_screenshot:" "$tmp/blender.log" >&2 || true
[ -s "$tmp/window.png" ] || { cat "$tmp/blender.log" >&2; echo "blender_screenshot: no screenshot" >&2; exit 1; }

# Area geometry from the driver: Blender's window origin is bottom-left,
# ImageMagick's top-left.
crop_of() {
  /usr/bin/python3 - "$tmp/window.json" "$1" <<'EOF'
import json, sys
g = json.load(open(sys.argv[1]))
a, h = g[sys.argv[2]], g["window"]["h"]
print("%dx%d+%d+%d" % (a["w"], a["h"], a["x"], h - a["y"] - a["h"]))
EOF
}
convert "$tmp/window.png" -crop "$(crop_of PROPERTIES)" +repage "$tmp/props.png"
convert "$tmp/window.png" -crop "$(crop_of VIEW_3D)" +repage "$tmp/viewport.png"

# Cut the tall panel in two at a gap between boxes (a run of at least 4
# uniform rows across the panel), the one that makes the taller half
# shortest, and set the halves side by side on the editor's background (the
# colour below the last panel).
convert "$tmp/props.png" -colorspace gray -depth 8 "$tmp/props.pgm"
cut=$(/usr/bin/python3 - "$tmp/props.pgm" <<'EOF'
import sys
import numpy as np
raw = open(sys.argv[1], "rb").read()
_, w, h, _ = raw.split(maxsplit=4)[:4]  # binary P5: magic, width, height, maxval
w, h = int(w), int(h)
img = np.frombuffer(raw[len(raw) - w * h:], np.uint8).reshape(h, w)
inner = img[:, 40:w - 20].astype(int)  # past the tab bar, short of the scrollbar
flat = inner.max(axis=1) == inner.min(axis=1)
cuts, y = [], h // 4
while y < h:
    if flat[y]:
        start = y
        while y < h and flat[y]:
            y += 1
        if y - start >= 4 and y < h:
            cuts.append((start + y) // 2)
    y += 1
if not cuts:
    sys.exit("blender_screenshot: no gap between boxes to cut the panel at")
print(min(cuts, key=lambda c: max(c, h - c)))
EOF
)
pw=$(identify -format %w "$tmp/props.png")
ph=$(identify -format %h "$tmp/props.png")
bg=$(convert "$tmp/props.png" -format "%[pixel:p{$((pw / 2)),$((ph - 2))}]" info:)
convert "$tmp/props.png" -crop "${pw}x${cut}+0+0" +repage "$tmp/top.png"
convert "$tmp/props.png" -crop "${pw}x$((ph - cut))+0+$cut" +repage "$tmp/bottom.png"
convert "$tmp/top.png" \( -size 16x1 "xc:$bg" \) "$tmp/bottom.png" \
  -background "$bg" -gravity north +append "$tmp/panel.png"

for name in panel viewport; do
  pngquant --speed 1 --force --output "$out/blender_$name.png" 256 "$tmp/$name.png"
  echo "blender_screenshot: wrote $out/blender_$name.png ($(identify -format '%wx%h' "$out/blender_$name.png"), $(( $(stat -c %s "$out/blender_$name.png") / 1024 )) KB)" >&2
done
