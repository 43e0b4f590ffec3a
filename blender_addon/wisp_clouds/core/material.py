"""wisp's optics as Cycles' Principled Volume: the numbers of the add-on's
material (the Blender layer's material.py builds the nodes from them).

Cycles' Principled Volume, per unit of its density D (the grid value times
the Density input k): sigma_s = D C and sigma_t = D (C + (1 - C)(1 - sqrt(Ca)))
(C colour, Ca absorption colour; Cycles svm_node_principled_volume).  wisp's
optics are sigma_s = d S and sigma_t = d (A + S) per channel, so with
k = max over channels of (A + S): C = S / k and sqrt(Ca) = 1 - A / (k - S).
Emission in wisp is d E: the density attribute times |E| drives Emission
Strength.

Cycles' volumes scatter with one Henyey-Greenstein lobe (Anisotropy g).
Every wisp phase maps to the HG lobe of the same mean cosine <alpha> (for
hg that is its g exactly; dual_hg, hg_draine and POV-Ray's Mie and
Rayleigh shapes lose their shape but keep <alpha>, the moment that sets
how far light diffuses through a thick cloud: the similarity relation
sigma_s (1 - g) of transport theory).  <alpha> comes from the library's own
k(alpha) by quadrature (wisp.phase_mean_cosine), not from retyped fits."""

import functools

from .. import binding


def principled(absorption, scattering_color, scattering, emission_color, emission):
    """(k, colour, absorption colour, emission strength, emission colour)
    of the optics A, S = colour x scale, E = colour x strength."""
    S = [c * scattering for c in scattering_color]
    A = absorption
    k = max(A + s for s in S)
    if k <= 0:
        return 0.0, (1.0, 1.0, 1.0), (1.0, 1.0, 1.0), 0.0, (0.0, 0.0, 0.0)
    C = tuple(s / k for s in S)
    Ca = []
    for s in S:
        room = k - s
        root = 1.0 - (A / room if room > 1e-12 else 0.0)
        Ca.append(max(0.0, min(1.0, root)) ** 2)
    E = [c * emission for c in emission_color]
    e = max(E)
    ecol = tuple(x / e for x in E) if e > 0 else (0.0, 0.0, 0.0)
    return k, C, tuple(Ca), e, ecol


@functools.lru_cache(maxsize=256)
def _mean_cosine(phase, params):
    return binding.wisp.phase_mean_cosine(phase, dict(params))


def anisotropy(phase, params):
    """Cycles' Anisotropy for a wisp phase and its parameters ({name:
    value}): its mean cosine, in [-1, 1] (0 without the library)."""
    if not binding.available():
        return 0.0
    # quadrature leaves ~1e-16 where the mean cosine is 0 by symmetry
    return max(-1.0, min(1.0, round(_mean_cosine(phase, tuple(sorted(params.items()))), 9) + 0.0))
