"""One fBm: the public noise API evaluates the models' own fractal.  The gas
model with its extras off (t = 0, no veins, no edge falloff, no rise
dissipation, power 1, density 1) is d(p) = min(1, 2 T(n) / A) with n =
frequency (p - centre of the bounds), T its rotated turbulence and A the
sum of the octave amplitudes (docs/models.md); a wisp.Noise with fractal
"turbulence_rotated" and the model's seed, basis, octaves, lacunarity and
gain gives T, and the formula, done in float32 as the model does it, must
give the model's densities bit for bit."""
import numpy as np
import pytest

import wisp

F = np.float32


def octave_amplitude(octaves, gain):
    n = int(octaves)
    frac = F(octaves) - F(n)
    total, amp = F(0), F(1)
    for _ in range(n):
        total = F(total + amp)
        amp = F(amp * F(gain))
    if frac > 0:
        total = F(total + F(frac * amp))
    return total


@pytest.mark.parametrize("basis,seed,octaves", [(0, 7, 5.5), (2, 3, 4.0), (1, 11, 6.25)])
def test_gas_noise_is_the_public_rotated_turbulence(basis, seed, octaves):
    lo, hi = (-1.5, 0.25, -0.5), (2.0, 1.75, 1.5)
    params = {"seed": seed, "basis": basis, "octaves": octaves, "frequency": 1.7,
              "lacunarity": 2.1, "gain": 0.55, "power": 1, "density": 1, "vein_amplitude": 0,
              "edge_falloff": 0, "rise_dissipation": 0}
    gas = wisp.Volume("gas", params=params, bounds=(lo, hi))
    noise = wisp.Noise(basis=basis, fractal="turbulence_rotated", seed=seed, octaves=octaves,
                       lacunarity=2.1, gain=0.55)
    rng = np.random.default_rng(5)
    pts = (np.array(lo, F) + rng.random((4000, 3), dtype=F) * (np.array(hi, F) - np.array(lo, F))).astype(F)
    centre = ((np.array(lo, F) + np.array(hi, F)) * F(0.5)).astype(F)
    n = ((pts - centre) * F(1.7)).astype(F)
    turb = noise(n)
    amp = octave_amplitude(octaves, 0.55)
    expect = np.minimum(F(1), (F(2) * turb) / amp).astype(F)
    got = gas.density(pts)
    assert np.count_nonzero(got) > 3000, "the gas should be non-zero almost everywhere inside"
    assert np.array_equal(got, expect), "max difference %g" % np.max(np.abs(got - expect))


def test_the_rotated_fbm_differs_from_the_plain_one():
    """The two step rules are different fractals (so the new names are not
    aliases): at lacunarity 2 their values differ at almost every point."""
    a = wisp.Noise(fractal="fbm", seed=2, octaves=5)
    b = wisp.Noise(fractal="fbm_rotated", seed=2, octaves=5)
    pts = np.random.default_rng(1).random((500, 3), dtype=F) * F(8)
    assert np.mean(a(pts) != b(pts)) > 0.99
