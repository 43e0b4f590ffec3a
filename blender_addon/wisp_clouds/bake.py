"""Baking wisp volumes into the .vdb files Blender's Volume objects show.

Live preview: request(ob) snapshots the object's settings on the main thread
(bpy is main-thread only), bumps the object's generation counter and hands
the job to one worker thread.  The worker bakes through the library (ctypes
releases the GIL, the library uses every core) and its progress callback
cancels as soon as a newer generation exists, so edits supersede a running
bake.  A timer on the main thread swaps finished files into the Volume.
In background mode (bpy.app.background) request() bakes synchronously, so a
script sees the new grid when its assignment returns."""

import os
import queue
import threading
import time

import bpy

from . import binding, cache, compat, foreign, spec
from .core import bake as core_bake
from .core import names

_lock = threading.Lock()
_latest = {}       # object name -> newest generation requested
_pending = {}      # object name -> job dict waiting for the worker
_wake = threading.Event()
_done = queue.Queue()
_worker = None
_running = 0       # jobs the worker is baking now
_stop = False
_TIMER_S = 0.02
suspended = False  # True while Bake sequence steps through frames
# None: synchronous exactly in background mode.  Tests set False to drive the
# threaded path headless (with wait_idle() standing in for the UI's timer).
synchronous = None


def snapshot(ob, props, scene, res):
    """Everything a bake needs, as plain Python values (thread-safe): the
    core's bake job of ob's volume description."""
    return core_bake.job(spec.volume_dict(ob, props), res, spec.wisp_time(props, scene))


def bake_to_file(job, path, progress=None):
    """Bakes job (from snapshot) and writes path placed for this Blender;
    returns seconds taken.  Raises WispError / RuntimeError; runs in any
    thread."""
    return core_bake.bake_to_file(job, path, compat.vdb_voxel_offset(), progress)


def _worker_loop():
    global _running
    while not _stop:
        _wake.wait(0.5)
        with _lock:
            if not _pending:
                _wake.clear()
                continue
            name, job = _pending.popitem()
            _running += 1
        gen = job["gen"]

        def still_wanted(_done_frac, name=name, gen=gen):
            return _latest.get(name) == gen and not _stop
        try:
            secs = bake_to_file(job, job["path"], progress=still_wanted)
            _done.put((name, gen, job["path"], secs, ""))
        except Exception as e:
            if not getattr(e, "cancelled", False):  # cancelled: superseded, a newer job waits
                _done.put((name, gen, None, 0.0, str(e)))
        finally:
            with _lock:
                _running -= 1


def _ensure_worker():
    global _worker, _stop
    if _worker is None or not _worker.is_alive():
        _stop = False
        _worker = threading.Thread(target=_worker_loop, name="wisp-preview", daemon=True)
        _worker.start()
    if not bpy.app.background and not bpy.app.timers.is_registered(_apply_results):
        bpy.app.timers.register(_apply_results, first_interval=_TIMER_S, persistent=True)


def _apply(name, gen, path, secs, err):
    ob = bpy.data.objects.get(name)
    if ob is None or _latest.get(name) != gen:
        if path and os.path.exists(path):
            os.remove(path)
        return
    p = ob.wisp
    p.bake_error = err
    if path:
        p.bake_ms = secs * 1000.0
        show(ob, path)


def show(ob, path):
    """Points ob's Volume at path (a single file) and drops the old one."""
    vol = ob.data
    if not foreign.owns_file(vol, bpy.context.scene):
        return
    old = bpy.path.abspath(vol.filepath) if vol.filepath else ""
    vol.is_sequence = False
    vol.filepath = path
    vol["wisp_file"] = path
    vol.grids.load()
    if old and old != path and os.path.basename(old).startswith(_prefix(ob)) and \
            os.path.exists(old):
        os.remove(old)


def _prefix(ob):
    return names.preview_prefix(ob.name)


def _apply_results():
    while True:
        try:
            item = _done.get_nowait()
        except queue.Empty:
            break
        try:
            _apply(*item)
        except Exception as e:  # never let a timer raise into Blender
            print("wisp: applying a preview failed:", e)
    return None if _stop else _TIMER_S


def request(ob, props=None, scene=None):
    """Re-bakes ob's preview: now (background mode) or on the worker.  props
    may be the evaluated object's wisp group (frame_change_post).  Returns
    the error text of a synchronous bake ("" when it worked or was queued)."""
    p = props if props is not None else ob.wisp
    if not ob.wisp.enabled or ob.type != "VOLUME" or not binding.available() or suspended:
        return ""
    if not p.live_preview or p.use_sequence:
        return ""
    scene = scene or bpy.context.scene
    if not foreign.owns_file(ob.data, scene):
        # a Volume reading the user's own file: never repointed (foreign.py)
        ob.wisp.bake_error = ("%s reads %s, a file wisp did not write: wisp never repoints it "
                              "(render it through its wisp (grid) panel)" % (ob.name, ob.data.filepath))
        return ob.wisp.bake_error
    name = ob.name
    with _lock:
        gen = _latest.get(name, 0) + 1
        _latest[name] = gen
    try:
        job = snapshot(ob, p, scene, p.preview_res)
    except Exception as e:
        ob.wisp.bake_error = str(e)
        return str(e)
    job["gen"] = gen
    try:
        job["path"] = os.path.join(cache.cache_dir(scene), "%s%06d.vdb" % (_prefix(ob), gen))
    except RuntimeError as e:
        ob.wisp.bake_error = str(e)
        return str(e)
    if bpy.app.background if synchronous is None else synchronous:
        try:
            secs = bake_to_file(job, job["path"])
        except Exception as e:  # an update callback must not raise into Blender
            ob.wisp.bake_error = str(e)
            return str(e)
        _apply(name, gen, job["path"], secs, "")
        return ""
    with _lock:
        _pending[name] = job
    _wake.set()
    _ensure_worker()
    return ""


def forget_all():
    """Drops every pending job and marks every running one stale, so that
    no result reaches an object (the file is being closed)."""
    with _lock:
        _pending.clear()
        for name in _latest:
            _latest[name] += 1  # counting on keeps every file name new


def wait_idle(timeout=10.0):
    """Waits until no preview job is pending or running, applying results
    (what the UI's timer does), for scripts and tests; True if idle."""
    end = time.time() + timeout
    while time.time() < end:
        with _lock:
            busy = bool(_pending) or _running > 0
        _apply_results()
        if not busy and _done.empty():
            return True
        time.sleep(0.005)
    return False


def shutdown():
    global _stop
    _stop = True
    _wake.set()
    if bpy.app.timers.is_registered(_apply_results):
        bpy.app.timers.unregister(_apply_results)
