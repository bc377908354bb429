"""The Python module against the CLI: the same parameters, the same checks,
the same image bit for bit."""
import os
import subprocess
import tempfile

import numpy as np
import pytest

import raybundle

CLI = os.environ["RB_CLI"]
SOURCE = os.environ["RB_SOURCE_DIR"]


def cli_render(args, out):
    subprocess.run([CLI, "render", *args, "-q", "-o", out], check=True)
    return raybundle.read_image(out)


@pytest.mark.parametrize("method, budget", [("bundle", 12), ("path", 4), ("light", 6)])
def test_render_is_bit_identical_to_the_cli(method, budget):
    image = raybundle.render("cornell", method=method, iterations=budget, seed=3, threads=2, resolution=(24, 16))
    assert image.dtype == np.float32 and image.shape == (16, 24, 3)
    with tempfile.TemporaryDirectory() as d:
        ref = cli_render(["cornell", "--method", method, "--iterations", str(budget), "--seed", "3",
                          "--threads", "2", "--resolution", "24x16"], os.path.join(d, "a.exr"))
    assert np.array_equal(image, ref)
    assert image.sum() > 0


def test_keywords_are_the_cli_parameters():
    a = raybundle.render("cornell", iterations=6, seed=1, resolution=(16, 16), gather_radius=1.0, direct="bundle")
    with tempfile.TemporaryDirectory() as d:
        b = cli_render(["cornell", "--iterations", "6", "--seed", "1", "--resolution", "16x16",
                        "--gather-radius", "1", "--direct", "bundle"], os.path.join(d, "b.exr"))
    assert np.array_equal(a, b)


def test_a_rank_is_the_cli_piece_of_a_run_of_several():
    # rank=R is --rank R: chain R of a run of several (docs/cluster.md); rank 0 is the plain run.
    args = dict(method="path", iterations=2, seed=5, resolution=(12, 8))
    plain = raybundle.render("furnace", **args)
    r0, r1 = (raybundle.render("furnace", **args, rank=r) for r in (0, 1))
    assert np.array_equal(plain, r0) and not np.array_equal(r0, r1)
    with tempfile.TemporaryDirectory() as d:
        ref = cli_render(["furnace", "--method", "path", "--spp", "2", "--seed", "5", "--resolution", "12x8",
                          "--rank", "1"], os.path.join(d, "r1.exr"))
    assert np.array_equal(r1, ref)


def test_the_array_owns_its_pixels_without_a_copy():
    image = raybundle.render("furnace", method="path", iterations=1, resolution=(8, 4))
    assert image.flags["C_CONTIGUOUS"] and not image.flags["OWNDATA"]  # a view of the film's memory
    assert image.base is not None


def test_bad_values_raise_value_error_with_the_cli_message():
    with pytest.raises(ValueError, match=r"^error: gather_radius: must be in \[0, 16\], got -1$"):
        raybundle.render("cornell", iterations=1, gather_radius=-1.0)
    with pytest.raises(ValueError, match=r"max_depth: not a parameter of method bundle \(it is one of path\)"):
        raybundle.render("cornell", iterations=1, max_depth=3)
    with pytest.raises(ValueError, match=r"unknown method"):
        raybundle.render("cornell", method="magic")
    with pytest.raises(ValueError, match=r"missing\.gltf: error: file not found"):
        raybundle.render("missing.gltf")
    with pytest.raises(ValueError, match=r"gather_radius: expected a number, a string or True/False"):
        raybundle.render("cornell", gather_radius=[1])
    with pytest.raises(ValueError, match=r"burn_in: 5 discards all 2 iterations"):
        raybundle.render("furnace", method="path", iterations=2, burn_in=5)


def test_render_object_iterates_progressive_images_with_its_state():
    r = raybundle.Render("furnace", method="path", iterations=6, every=2, resolution=(8, 8), seed=2)
    seen = []
    for image in r:
        seen.append((r.iterations, r.estimates, image.shape))
        assert r.elapsed >= 0
    assert [s[0] for s in seen] == [2, 4, 6]
    assert [s[1] for s in seen] == [2, 4, 6]   # one estimate per pass
    assert r.finished
    # Burnt-in iterations are not estimates.
    burnt = raybundle.Render("furnace", iterations=4, every=2, resolution=(8, 8), burn_in=2)
    assert [burnt.estimates for _ in burnt] == [0, 2]
    # The last image is the whole render's.
    assert np.array_equal(image, raybundle.render("furnace", method="path", iterations=6, resolution=(8, 8), seed=2))


def test_furnace_is_le_over_one_minus_rho():
    # L = Le / (1 - rho) = 0.5 / 0.5 = 1 everywhere, within the path tracer's
    # noise: 5 standard errors of the image mean, from the spread of the
    # pixels (independent paths; a pixel's channels share theirs), and the
    # power of that criterion as every statistical test states it
    # (docs/reliability.md, "Test power").
    image = raybundle.render("furnace", method="path", iterations=64, resolution=(16, 16), seed=5)
    pixels = image.reshape(-1, image.shape[-1]).mean(axis=1)
    se = pixels.std(ddof=1) / np.sqrt(pixels.size)
    print(f"  furnace image mean: resolves ±{500 * se:.2f}% at 5σ (reference 1, standard error {se:.3g})")
    assert 5 * se <= 0.05
    assert abs(image.mean() - 1.0) < 5 * se


def test_compare_load_scene_and_image_files():
    a = raybundle.render("furnace", method="path", iterations=2, resolution=(8, 8), seed=1)
    errors = raybundle.compare(a, a)
    assert errors == {"relative_l1": 0.0, "rmse": 0.0, "rel_mse": 0.0}
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "a.exr")
        raybundle.write_exr(path, a)
        assert np.array_equal(raybundle.read_image(path), a)
        assert raybundle.compare(path, a)["rmse"] == 0.0
    scene = raybundle.load_scene(os.path.join(SOURCE, "data", "cornell-box.gltf"))
    assert scene["patches"] == 32 and scene["warnings"] == []
    assert scene["emitted_power"][0] == pytest.approx(729007, rel=1e-5)
    with pytest.raises(ValueError, match="size"):
        raybundle.compare(a, np.zeros((4, 8, 3), np.float32))


def test_the_gil_is_released_while_rendering():
    import threading
    import time
    done = threading.Event()
    worker = threading.Thread(target=lambda: (raybundle.render("cornell", time=1.0, resolution=(32, 32)), done.set()))
    ticks = 0
    worker.start()
    while not done.is_set():
        ticks += 1   # Python code runs beside the render
        time.sleep(0.01)
    worker.join()
    assert ticks > 20


def test_ctrl_c_interrupts_a_render_cleanly():
    import signal
    import sys
    import time
    code = ("import raybundle\n"
            "try:\n"
            "    raybundle.render('cornell', time=60, resolution=(64, 64))\n"
            "except KeyboardInterrupt:\n"
            "    print('interrupted')\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, env=os.environ)
    time.sleep(2.0)
    start = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert out.strip() == b"interrupted"
    assert p.returncode == 0
    assert time.monotonic() - start < 5
