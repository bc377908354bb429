"""The iteration schemes in the furnace (docs/experiments.md), as a script:
relative L1 error against the exact image after 10, 100, 1000 and 3000
iterations of each scheme, without and with a burn-in of 50.

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/furnace_schemes.py
"""
import raybundle

# L = Le / (1 - rho) = 1 / 0.2 = 5 everywhere: the exact image is a constant 5.
exact = raybundle.render("furnace:albedo=0,emission=5", resolution=(64, 64), iterations=1)
print("scheme  K   " + "  ".join(f"{n:>7}" for n in (10, 100, 1000, 3000)))
for burn_in in (0, 50):
    for scheme in ("normal", "semi", "dstep"):
        r = raybundle.Render("furnace:albedo=0.8,emission=1", resolution=(64, 64), iterations=3000, every=10,
                             sequence="pcg", scheme=scheme, walk_length=8, burn_in=burn_in, threads=2)
        errors = {}
        for image in r:
            if r.iterations in (10, 100, 1000, 3000) and r.estimates > 0:
                errors[r.iterations] = raybundle.compare(image, exact)["relative_l1"]
        print(f"{scheme:7} {burn_in:<3} " + "  ".join(f"{errors[n]:7.3g}" if n in errors else "      —"
                                                     for n in (10, 100, 1000, 3000)))
