#!/usr/bin/env python3
"""The refit decay curve: per frame of a deforming sequence, the SAH cost of
the structure and the render time when the moving mesh's tree is refitted
every frame (rebuild refit with no limit) against rebuilt every frame
(rebuild changed), and what each frame's build took. A refitted tree keeps
the first frame's topology; as the mesh's patches fly apart its boxes grow
and overlap, its cost rises and so does the render's time, until a rebuild
pays for itself: the refit-limit setting is where that happens.

    /usr/bin/python3 experiments/refit_decay.py [--frames 40] [--triangles 60000] [--scatter 1.5]
        [--accel bvh-sah] [--out build/refit_decay]     (writes decay.csv and decay.png there)
    /usr/bin/python3 experiments/refit_decay.py --sweep 1.1,1.3,2,4    (the total at each refit limit)

The figure in docs/img/refit_decay.png is this script's, run as its docstring
says (docs/performance.md names the run)."""
import argparse
import csv
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
import rtlab  # noqa: E402

POLICIES = {"rebuilt every frame": {"rebuild": "changed"},
            "refitted every frame": {"rebuild": "refit", "refit_limit": "100"},
            "refit, limit 1.3 (default)": {"rebuild": "refit"}}


def frames_of(args):
    folder = Path(args.out) / "frames"
    if not folder.is_dir():
        subprocess.run([sys.executable, str(ROOT / "experiments" / "generate.py"), "deform", "--frames",
                        str(args.frames), "--triangles", str(args.triangles), "--scatter", str(args.scatter),
                        "-o", str(folder)], check=True, stdout=subprocess.DEVNULL)
    return sorted(folder.glob("*.json"))


def run(paths, settings, renders):
    """Per frame: SAH cost, build ms (layout and build), render ms (the
    median of `renders`), and the image, for the byte check."""
    rows = []
    for k, scene in enumerate(rtlab.sequence(paths)):
        scene.commit(frames=len(paths), **settings)
        times, img = [], None
        for _ in range(renders):
            t0 = time.perf_counter()
            img = scene.render(0, frames=len(paths), **settings)
            times.append((time.perf_counter() - t0) * 1e3)
        st = scene.stats()
        rows.append({"frame": k, "sah_cost": st["accel.sah_cost"], "build_ms": scene.layout_ms + scene.build_ms,
                     "render_ms": statistics.median(times), "refitted": int(st.get("accel.trees_refitted", 0)),
                     "ratio": st.get("accel.trees_refit_cost_ratio", 1.0), "image": img.tobytes()})
    return rows


def plot(by, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    for (name, rows), colour in zip(by.items(), ("C0", "C1", "C2")):
        frames = [r["frame"] for r in rows]
        a.plot(frames, [r["sah_cost"] for r in rows], color=colour, label=name)
        b.plot(frames, [r["render_ms"] for r in rows], color=colour, label=f"{name}: render")
        b.plot(frames, [r["build_ms"] for r in rows], color=colour, linestyle=":", label=f"{name}: layout + build")
    a.set(xlabel="frame", ylabel="SAH cost of the structure", title="Refit decay: SAH cost")
    b.set(xlabel="frame", ylabel="ms", title="Render and build time per frame")
    a.legend(fontsize=8)
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=40)
    ap.add_argument("--triangles", type=int, default=60000)
    ap.add_argument("--scatter", type=float, default=1.5)
    ap.add_argument("--accel", default="bvh-sah")
    ap.add_argument("--renders", type=int, default=3, help="timed renders per frame (their median)")
    ap.add_argument("--out", default=str(ROOT / "build" / "refit_decay"))
    ap.add_argument("--sweep", help="instead: the sequence's total ms under refit at each of these limits (1.1,1.3,...)")
    args = ap.parse_args(argv)
    Path(args.out).mkdir(parents=True, exist_ok=True)
    paths = frames_of(args)
    if args.sweep:
        for limit in ["rebuilt"] + args.sweep.split(","):
            s = {"rebuild": "changed"} if limit == "rebuilt" else {"rebuild": "refit", "refit_limit": limit}
            rows = run(paths, {"accel": args.accel, **s}, args.renders)
            print(f"refit limit {limit}: render + layout + build {sum(r['render_ms'] + r['build_ms'] for r in rows):.0f}"
                  f" ms, {sum(r['refitted'] for r in rows)} of {len(rows)} frames refitted")
        return 0
    by = {name: run(paths, {"accel": args.accel, **s}, args.renders) for name, s in POLICIES.items()}
    fresh, refit, limited = by.values()
    same = sum(a["image"] == b["image"] == c["image"] for a, b, c in zip(fresh, refit, limited))
    with open(Path(args.out) / "decay.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["frame", "cost_rebuilt", "cost_refitted", "cost_ratio", "tree_ratio", "render_ms_rebuilt",
                    "render_ms_refitted", "build_ms_rebuilt", "build_ms_refitted", "cost_limited", "render_ms_limited",
                    "build_ms_limited", "refitted_limited"])
        for a, b, c in zip(fresh, refit, limited):
            w.writerow([a["frame"], f"{a['sah_cost']:.3f}", f"{b['sah_cost']:.3f}",
                        f"{b['sah_cost'] / a['sah_cost']:.3f}", f"{b['ratio']:.3f}", f"{a['render_ms']:.1f}",
                        f"{b['render_ms']:.1f}", f"{a['build_ms']:.1f}", f"{b['build_ms']:.1f}",
                        f"{c['sah_cost']:.3f}", f"{c['render_ms']:.1f}", f"{c['build_ms']:.1f}", c["refitted"]])
    plot(by, Path(args.out) / "decay.png")
    print(f"{len(paths)} frames, {args.accel}; images identical under both: {same} of {len(paths)}")
    print("frame | SAH cost: rebuilt, refitted (its tree's own ratio) | render ms: rebuilt, refitted | build ms: "
          "rebuilt, refitted | limit 1.3: cost, render ms, build ms, refitted")
    for a, b, c in zip(fresh, refit, limited):
        print(f"{a['frame']:5d} | {a['sah_cost']:7.2f} {b['sah_cost']:7.2f} ({b['ratio']:4.2f}) | {a['render_ms']:6.1f} "
              f"{b['render_ms']:6.1f} | {a['build_ms']:5.1f} {b['build_ms']:5.1f} | {c['sah_cost']:7.2f} "
              f"{c['render_ms']:6.1f} {c['build_ms']:5.1f} {c['refitted']}")
    totals = {n: sum(r["render_ms"] + r["build_ms"] for r in rows) for n, rows in by.items()}
    print("render + layout + build over the sequence: " + ", ".join(f"{n} {t:.0f} ms" for n, t in totals.items()))
    print(f"wrote {Path(args.out) / 'decay.csv'} and {Path(args.out) / 'decay.png'}")
    return 0 if same == len(paths) else 1


if __name__ == "__main__":
    sys.exit(main())
