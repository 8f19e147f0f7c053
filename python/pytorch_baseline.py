"""The PyTorch baseline of `vkgesture-baselines` (issue 11): the same network (audio2gestures.py,
docs/design.md's table) on the CPU, measured as the bench measures vkgesture:
- training: the reconstruction step of `vkgesture train-step` (training-mode BatchNorm,
  loss = mean |y - target|, backward, Adam with lr 1e-4, betas 0.9 / 0.999, eps 1e-8) at
  batch 16, in windows/s;
- inference: one 128-frame window at batch 1 in eval mode, in ms.
Prints one JSON object. Exits 77 (with {"skipped": why}) when torch does not import."""

import argparse
import json
import os
import sys
import time

SKIP = 77
# The forward's FLOPs per window (docs/design.md: 0.68 GFLOP); a training step is ~3 forwards
# (forward, backward-data, backward-weight), as tools/baselines/ counts it.
FORWARD_GFLOP = 0.68


def timed(step, warmup, min_seconds, min_repeats):
    """Seconds per call of step after warmup calls, over at least min_repeats calls and
    min_seconds."""
    for _ in range(warmup):
        step()
    repeats = 0
    start = time.perf_counter()
    while True:
        step()
        repeats += 1
        elapsed = time.perf_counter() - start
        if repeats >= min_repeats and elapsed >= min_seconds:
            return elapsed / repeats


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--threads", type=int, default=os.cpu_count(),
                        help="torch.set_num_threads (the bench passes its own thread count)")
    parser.add_argument("--batch", type=int, default=16, help="training windows per step")
    parser.add_argument("--width", type=int, default=256, help="network width")
    parser.add_argument("--min-time", type=float, default=2.0,
                        help="seconds each measurement runs at least")
    args = parser.parse_args()
    try:
        import torch
    except ImportError as e:
        print(json.dumps({"skipped": f"torch does not import in {sys.executable}: {e}"}))
        return SKIP
    sys.dont_write_bytecode = True  # no __pycache__ in the source tree
    from audio2gestures import Audio2Gestures  # beside this script, on sys.path

    load_before = os.getloadavg()[0]
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    model = Audio2Gestures(args.width)
    outputs = model.body_outputs + 34
    n = args.batch
    features = torch.randn(n, model.frames, 29)
    pose = torch.randn(n, model.body_outputs + 24)
    target = torch.randn(n, outputs, model.frames)
    optimizer = torch.optim.Adam(model.parameters(), lr=1e-4, betas=(0.9, 0.999), eps=1e-8)

    def train_step():
        loss = torch.nn.functional.l1_loss(model(features, pose), target)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()

    model.train()
    step_seconds = timed(train_step, 2, args.min_time, 3)

    model.eval()
    one_features, one_pose = features[:1].clone(), pose[:1].clone()

    def infer():
        with torch.no_grad():
            model(one_features, one_pose)

    window_seconds = timed(infer, 3, args.min_time, 10)
    print(json.dumps({
        "torch": torch.__version__,
        "threads": torch.get_num_threads(),
        "batch": n,
        "width": args.width,
        "train_step_ms": step_seconds * 1e3,
        "train_windows_per_s": n / step_seconds,
        "train_gflop_per_s": n * 3 * FORWARD_GFLOP / step_seconds,
        "inference_ms_per_window": window_seconds * 1e3,
        "inference_windows_per_s": 1.0 / window_seconds,
        # PyTorch's OpenMP threads spin-wait: other work on the cores slows it badly.
        "load_average": [load_before, os.getloadavg()[0]],
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
