#!/usr/bin/env python3
"""CSG-TL parity: libcsg's C++ forward pass (and gradients, when the driver writes them)
against the plain-PyTorch reference in csg_torch_reference.py.

  check_parity.py --driver PATH/csg_model_parity_driver [--keep DIR] [--shipped FILE.csgm ...]

--shipped: also recompute, in PyTorch, the self-test cases stored in trained weights files. The
shipped models store real validation graphs (iTHOR rooms x21-x25 with a target), so this is the
parity check on real scenes with the real weights.

Exits 0 on agreement, 1 on a mismatch, 77 (CTest: skipped) when torch is not importable.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

try:
    import torch
except ImportError as e:  # pragma: no cover
    print(f"SKIP: torch is not importable ({e}); install python3-torch", file=sys.stderr)
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csg_torch_reference as ref  # noqa: E402

FWD_REL = 1e-5
GRAD_REL = 1e-4


def close(a, b, rel, floor):
    """|a - b| <= rel * max(|b|, floor), elementwise."""
    return (a - b).abs() <= rel * torch.maximum(b.abs(), torch.full_like(b, floor))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver", required=True)
    ap.add_argument("--emulator", default="",
                    help="run the driver through this command (a cross build's qemu-user, ';'-separated as CMake gives it)")
    ap.add_argument("--keep", help="write the driver's files here and keep them")
    ap.add_argument("--shipped", nargs="*", default=[], help="trained weights files whose test cases to check")
    args = ap.parse_args()
    torch.set_num_threads(1)
    out = args.keep or tempfile.mkdtemp(prefix="csg-parity-")
    wrapper = [w for w in args.emulator.split(";") if w]
    subprocess.run(wrapper + [args.driver, out] + list(args.shipped), check=True)
    manifest = json.load(open(os.path.join(out, "manifest.json")))
    failures, checked, grads_checked = 0, 0, 0
    worst_fwd, worst_grad = 0.0, 0.0
    for case in manifest:
        header, T32 = ref.load_weights(os.path.join(out, case["weights"]), torch.float32)
        _, T64 = ref.load_weights(os.path.join(out, case["weights"]), torch.float64)
        data = json.load(open(os.path.join(out, case["data"])))
        for k, rec in enumerate(data["inputs"]):
            g = ref.graph_from_json(rec["input"], torch.float32)
            with torch.no_grad():
                logits = ref.forward(header, T32, g)
            prob = ref.probabilities(header, logits, g["scored"])
            want = torch.tensor(rec["prob"], dtype=torch.float32)
            ok = close(want, prob, FWD_REL, 1e-3)
            checked += 1
            if len(want):
                worst_fwd = max(worst_fwd, float(((want - prob).abs() / prob.abs().clamp_min(1e-3)).max()))
            if not bool(ok.all()):
                i = int((~ok).nonzero()[0])
                print(f"FAIL {case['name']} input {k} (N={len(want)}, flow={case['flow']}, beta={case['beta']}): "
                      f"node {i}: C++ {float(want[i]):.9g}, PyTorch {float(prob[i]):.9g}")
                failures += 1
            if "grad" in rec:
                # float64 autograd on the same graph; C++ gradients are float64 too
                g64 = ref.graph_from_json(rec["input"], torch.float64)
                params = {n: t.clone().requires_grad_(True) for n, t in T64.items()}
                labels = torch.tensor(rec["labels"], dtype=torch.float64)
                # the loss reads the scored nodes; known movable nodes after them are context
                loss = ref.training_loss(ref.forward(header, params, g64)[:g64["scored"]], labels, rec.get("pos_weight", 1.0),
                                         rec.get("bce_weight", 1.0), rec.get("listwise_weight", 0.0))
                loss.backward()
                grads_checked += 1
                for name, cg in rec["grad"].items():
                    tg = params[name].grad.reshape(-1)
                    cg = torch.tensor(cg, dtype=torch.float64).reshape(-1)
                    scale = float(tg.abs().max()) if tg.numel() else 0.0
                    err = (cg - tg).abs().max() if tg.numel() else torch.tensor(0.0)
                    # gradients that are zero in exact arithmetic (the key bias, att_dst with one
                    # neighbour) are rounding noise of ~1e-17: judge them against a 1e-9 floor
                    rel = float(err) / max(scale, 1e-9)
                    worst_grad = max(worst_grad, rel)
                    if os.environ.get("CSG_PARITY_VERBOSE") and rel > 1e-8:
                        print(f"  {case['name']} input {k} {name}: relative {rel:.3g} (scale {scale:.3g})")
                    if rel > GRAD_REL:
                        print(f"FAIL {case['name']} input {k}: gradient of {name}: max error {float(err):.3g}, "
                              f"scale {scale:.3g} (relative {rel:.3g})")
                        failures += 1
                if abs(float(loss) - rec["loss"]) > GRAD_REL * max(abs(float(loss)), 1e-6):
                    print(f"FAIL {case['name']} input {k}: loss C++ {rec['loss']}, PyTorch {float(loss)}")
                    failures += 1
    real, worst_real = 0, 0.0
    for path in args.shipped:
        header, T32 = ref.load_weights(path, torch.float32)
        for k, case in enumerate(header["test_cases"]):
            g = ref.graph_from_json(case["input"], torch.float32)
            with torch.no_grad():
                prob = ref.probabilities(header, ref.forward(header, T32, g), g["scored"])
            want = torch.tensor(case["output"], dtype=torch.float32)
            real += 1
            if len(want):
                worst_real = max(worst_real, float(((want - prob).abs() / prob.abs().clamp_min(1e-3)).max()))
            ok = close(want, prob, FWD_REL, 1e-3)
            if not bool(ok.all()):
                i = int((~ok).nonzero()[0])
                print(f"FAIL {os.path.basename(path)} test case {k} (N={len(want)}): node {i}: "
                      f"C++ {float(want[i]):.9g}, PyTorch {float(prob[i]):.9g}")
                failures += 1
    if args.shipped:
        print(f"parity on real scenes: {real} stored graphs of {len(args.shipped)} trained models, worst relative "
              f"difference {worst_real:.2e} (limit {FWD_REL})")
    print(f"parity: {checked} forward inputs over {len(manifest)} models, worst relative difference "
          f"{worst_fwd:.2e} (limit {FWD_REL}); {grads_checked} gradient sets, worst {worst_grad:.2e} "
          f"(limit {GRAD_REL}); {failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
