#!/usr/bin/env python3
"""The Cornell box in Mitsuba 3 (scalar_rgb): speed and error against the converged reference.

Builds the scene from fixtures/cornell/scene.json (the data copy of
../shared/reference/cornell/README.md), renders it with Mitsuba's `path` integrator
(unlimited depth, box filter, independent sampler) at the given resolutions, sample counts
and seeds, and reports for each render: wall and CPU seconds, samples per second
(width * height * spp / wall seconds), and the error against mts_pub_1024.exr (512x512,
1024 spp) box-filtered down to the resolution.

Metrics (all on linear RGB, every channel of every pixel counted, float64):
  rmse_clamped   sqrt(mean((clip(img,0,1) - clip(ref,0,1))^2))    -- the reference README's metric
  rmse           the same without clamping (dominated by the emitter's outline)
  rmse_masked    rmse_clamped leaving out the emitter rectangle (pixels within 2 px of a
                 reference pixel whose largest channel is > 1; a rectangle, see emitter_mask)
  mean           mean(img) over all pixels and channels (unclamped)
  bias           mean(img) / mean(ref) over pixels whose reference channels are all < 1

Run it in the peers' environment (scripts/render-peers-env):
  .venv-render/bin/python bench/cornell_mitsuba.py --res 512 --spp 4 16 64 --seeds 1001
  .venv-render/bin/python bench/cornell_mitsuba.py --res 128 --spp 4 16 64 256 \
      --seeds 1001 1002 1003 1004 1005 --json out.json
  .venv-render/bin/python bench/cornell_mitsuba.py --write-references fixtures/cornell
  .venv-render/bin/python bench/cornell_mitsuba.py --compare csgkit.exr   # any renderer's image
"""

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import OpenEXR

REPO = Path(__file__).resolve().parent.parent
SCENE_JSON = REPO / "fixtures" / "cornell" / "scene.json"
REFERENCE_SIZE = 512


def find_reference(explicit):
    """The converged reference: --reference, else ../shared relative to the repo or worktree."""
    candidates = [Path(explicit)] if explicit else [
        REPO.parent / "shared/reference/cornell/mts_pub_1024.exr",
        REPO.parent.parent / "shared/reference/cornell/mts_pub_1024.exr",
        Path("/work/shared/reference/cornell/mts_pub_1024.exr"),
    ]
    for path in candidates:
        if path.is_file():
            return path
    sys.exit(f"error: reference image not found (tried {', '.join(map(str, candidates))}); "
             "pass --reference PATH")


def read_exr_rgb(path):
    channels = OpenEXR.File(str(path)).channels()
    for grouped in ("RGB", "RGBA"):
        if grouped in channels:
            return channels[grouped].pixels[..., :3].astype(np.float64)
    missing = [c for c in "RGB" if c not in channels]
    if missing:
        sys.exit(f"error: {path} has channels {sorted(channels)}, expected R, G and B")
    return np.stack([channels[c].pixels for c in "RGB"], axis=-1).astype(np.float64)


def write_exr_rgb(path, image):
    """Writes float32 R, G, B channels, ZIP-compressed (lossless), row 0 at the top."""
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    channels = {"RGB": np.ascontiguousarray(image, dtype=np.float32)}
    with OpenEXR.File(header, channels) as out:
        out.write(str(path))


def box_downsample(image, factor):
    """Mean over factor x factor blocks: the box filter of a box-filtered image is exact."""
    h, w, c = image.shape
    if h % factor or w % factor:
        raise ValueError(f"{w}x{h} is not divisible by {factor}")
    return image.reshape(h // factor, factor, w // factor, factor, c).mean(axis=(1, 3))


def reference_at(reference, size):
    if REFERENCE_SIZE % size:
        sys.exit(f"error: resolution {size} must divide {REFERENCE_SIZE}")
    return box_downsample(reference, REFERENCE_SIZE // size)


def emitter_mask(reference, margin=2):
    """Rows/columns (inclusive) of the rectangle of pixels within `margin` px (Chebyshev) of a
    reference pixel whose largest channel exceeds 1: the light and its outline."""
    rows, cols = np.nonzero(reference.max(axis=2) > 1.0)
    h, w, _ = reference.shape
    return [max(int(rows.min()) - margin, 0), min(int(rows.max()) + margin, h - 1),
            max(int(cols.min()) - margin, 0), min(int(cols.max()) + margin, w - 1)]


def metrics(image, reference, mask_rect):
    clamped_diff = np.clip(image, 0, 1) - np.clip(reference, 0, 1)
    keep = np.ones(reference.shape[:2], dtype=bool)
    r0, r1, c0, c1 = mask_rect
    keep[r0:r1 + 1, c0:c1 + 1] = False
    below_one = reference.max(axis=2) < 1.0
    return {
        "rmse_clamped": float(np.sqrt(np.mean(clamped_diff ** 2))),
        "rmse": float(np.sqrt(np.mean((image - reference) ** 2))),
        "rmse_masked": float(np.sqrt(np.mean(clamped_diff[keep] ** 2))),
        "mean": float(image.mean()),
        "bias": float(image[below_one].mean() / reference[below_one].mean()),
    }


def write_obj(path, quads):
    """One OBJ of quads as triangle fans (v0,v1,v2),(v0,v2,v3); vertices not shared between quads."""
    lines = []
    for i, quad in enumerate(quads):
        lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in quad]
        b = 4 * i + 1
        lines += [f"f {b} {b + 1} {b + 2}", f"f {b} {b + 2} {b + 3}"]
    path.write_text("\n".join(lines) + "\n")


def mitsuba_scene(mi, scene, size, workdir):
    """Mitsuba scene dictionary from scene.json at size x size pixels."""
    def diffuse(albedo):
        return {"type": "diffuse", "reflectance": {"type": "rgb", "value": albedo}}

    cam = scene["camera"]
    assert cam["fov_axis"] == "horizontal"
    result = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": -1, "rr_depth": 5, "hide_emitters": False},
        "sensor": {
            "type": "perspective",
            "fov": cam["fov_deg"],
            "fov_axis": "x",
            "to_world": mi.ScalarTransform4f().look_at(
                origin=cam["eye"], target=cam["target"], up=cam["up"]),
            "film": {"type": "hdrfilm", "width": size, "height": size,
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"},
            "sampler": {"type": "independent", "sample_count": 1},
        },
    }
    for surface in scene["surfaces"]:
        obj = workdir / f"{surface['name']}.obj"
        write_obj(obj, surface["quads"])
        albedo = scene["materials"][surface["material"]]["albedo"]
        result[surface["name"]] = {"type": "obj", "filename": str(obj), "face_normals": True,
                                   "bsdf": diffuse(albedo)}
    light = scene["light"]
    obj = workdir / "light.obj"
    write_obj(obj, [light["quad"]])
    result["light"] = {
        "type": "obj", "filename": str(obj), "face_normals": True,
        "bsdf": diffuse(scene["materials"][light["reflectance_material"]]["albedo"]),
        "emitter": {"type": "area", "radiance": {"type": "rgb", "value": light["radiance"]}},
    }
    return result


def cpu_seconds():
    t = os.times()
    return t.user + t.system


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--res", type=int, nargs="+", default=[128], help="square resolutions")
    parser.add_argument("--spp", type=int, nargs="+", default=[4, 16, 64])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1001])
    parser.add_argument("--reference", help="path of mts_pub_1024.exr")
    parser.add_argument("--json", help="write all measurements to this file")
    parser.add_argument("--summary", help="merge statistics over seeds into this fixture JSON")
    parser.add_argument("--save-images", help="folder for the rendered EXRs")
    parser.add_argument("--compare", metavar="EXR",
                        help="print the metrics of this image (any renderer's) as JSON and stop")
    parser.add_argument("--write-references", metavar="DIR",
                        help="write reference_512.exr and reference_128.exr to DIR and stop")
    args = parser.parse_args()

    reference = read_exr_rgb(find_reference(args.reference))
    if reference.shape != (REFERENCE_SIZE, REFERENCE_SIZE, 3):
        sys.exit(f"error: reference is {reference.shape}, expected 512x512 RGB")
    if args.compare:
        image = read_exr_rgb(args.compare)
        if image.shape[0] != image.shape[1]:
            sys.exit(f"error: {args.compare} is {image.shape[1]}x{image.shape[0]}, expected square")
        ref = reference_at(reference, image.shape[0])
        mask = emitter_mask(ref)
        print(json.dumps({"res": image.shape[0], "mask_rect": mask, **metrics(image, ref, mask)}))
        return
    if args.write_references:
        for size in (512, 128):
            write_exr_rgb(Path(args.write_references) / f"reference_{size}.exr",
                          reference_at(reference, size))
        return

    import drjit as dr
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    mi.set_log_level(mi.LogLevel.Warn)
    scene_data = json.loads(SCENE_JSON.read_text())
    info = {"mitsuba": mi.__version__, "drjit": dr.__version__, "variant": "scalar_rgb",
            "threads": dr.thread_count(), "nproc": os.cpu_count(), "runs": []}
    print(f"# Mitsuba {mi.__version__} scalar_rgb, {info['threads']} threads, "
          f"{info['nproc']} CPUs", flush=True)
    print("| res | spp | seed | wall s | CPU s | Msamples/s (wall) | Msamples/CPU s | RMSE clamped "
          "| RMSE masked | RMSE | mean | bias |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for size in args.res:
            ref = reference_at(reference, size)
            mask = emitter_mask(ref)
            scene = mi.load_dict(mitsuba_scene(mi, scene_data, size, Path(tmp)))
            mi.render(scene, spp=1, seed=0)  # warm-up: first-call allocations
            for spp in args.spp:
                for seed in args.seeds:
                    wall0, cpu0 = time.perf_counter(), cpu_seconds()
                    image = np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)
                    wall, cpu = time.perf_counter() - wall0, cpu_seconds() - cpu0
                    run = {"res": size, "spp": spp, "seed": seed, "wall_seconds": wall,
                           "cpu_seconds": cpu, "samples_per_second": size * size * spp / wall,
                           "samples_per_cpu_second": size * size * spp / cpu,
                           "mask_rect": mask, **metrics(image, ref, mask)}
                    info["runs"].append(run)
                    if args.save_images:
                        write_exr_rgb(Path(args.save_images) / f"mitsuba_{size}_{spp}_{seed}.exr",
                                      image)
                    print(f"| {size} | {spp} | {seed} | {wall:.2f} | {cpu:.2f} | "
                          f"{run['samples_per_second'] / 1e6:.3f} | "
                          f"{run['samples_per_cpu_second'] / 1e6:.3f} | {run['rmse_clamped']:.5f} | "
                          f"{run['rmse_masked']:.5f} | {run['rmse']:.4f} | {run['mean']:.5f} | "
                          f"{run['bias']:.4f} |", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(info, indent=1) + "\n")
    if args.summary:
        write_summary(Path(args.summary), info, reference)


STATISTICS = ("rmse_clamped", "rmse_masked", "rmse", "mean", "bias", "wall_seconds",
              "cpu_seconds", "samples_per_second", "samples_per_cpu_second")


def spread(values):
    v = np.array(values, dtype=np.float64)
    return {"mean": float(v.mean()), "std": float(v.std(ddof=1)) if len(v) > 1 else None,
            "min": float(v.min()), "max": float(v.max())}


def write_summary(path, info, reference):
    """Merges this run's per-(res, spp) statistics over seeds into the fixture JSON at path."""
    doc = json.loads(path.read_text()) if path.exists() else {}
    doc.update({k: info[k] for k in ("mitsuba", "drjit", "variant", "threads", "nproc")})
    doc["made_by"] = ("bench/cornell_mitsuba.py (see fixtures/cornell/README.md); Mitsuba path "
                      "integrator, max_depth -1 (unlimited), rr_depth 5, box filter, independent "
                      "sampler, scene from fixtures/cornell/scene.json")
    doc["metrics"] = {
        "rmse_clamped": "sqrt(mean((clip(img,0,1)-clip(ref,0,1))^2)) over all pixels and all 3 "
                        "channels of linear RGB (the reference README's metric)",
        "rmse": "the same without clamping",
        "rmse_masked": "rmse_clamped over the pixels outside reference.emitter_mask_rect "
                       "[row0,row1,col0,col1] inclusive, row 0 = top",
        "mean": "mean(img) over all pixels and channels, unclamped",
        "bias": "mean(img)/mean(ref), both over the pixels whose 3 reference channels are all < 1",
        "seconds": "wall_seconds around mi.render only (scene loaded, one 1-spp warm-up before); "
                   "cpu_seconds = user+system CPU of the process over the same span",
        "samples_per_second": "res*res*spp / wall_seconds; samples_per_cpu_second uses cpu_seconds",
        "spread": "mean, std (ddof=1), min, max over the seeds",
    }
    doc.setdefault("reference", {})
    doc.setdefault("mitsuba_runs", {})
    for size in sorted({run["res"] for run in info["runs"]}):
        ref = reference_at(reference, size)
        below_one = ref.max(axis=2) < 1.0
        doc["reference"][str(size)] = {
            "file": f"reference_{size}.exr",
            "box_filter": f"{REFERENCE_SIZE // size}x{REFERENCE_SIZE // size}",
            "mean": float(ref.mean()),
            "mean_rgb": [float(x) for x in ref.mean(axis=(0, 1))],
            "mean_clamped": float(np.clip(ref, 0, 1).mean()),
            "mean_where_below_one": float(ref[below_one].mean()),
            "pixels_below_one": int(below_one.sum()),
            "emitter_mask_rect": emitter_mask(ref),
        }
    keys = sorted({(run["res"], run["spp"]) for run in info["runs"]})
    for size, spp in keys:
        runs = [r for r in info["runs"] if (r["res"], r["spp"]) == (size, spp)]
        doc["mitsuba_runs"][f"{size}x{size}@{spp}spp"] = {
            "res": size, "spp": spp, "seeds": [r["seed"] for r in runs],
            **{k: spread([r[k] for r in runs]) for k in STATISTICS},
            "per_seed": [{k: r[k] for k in ("seed",) + STATISTICS} for r in runs],
        }
    doc["mitsuba_runs"] = dict(sorted(doc["mitsuba_runs"].items(),
                                      key=lambda kv: (kv[1]["res"], kv[1]["spp"])))
    path.write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
