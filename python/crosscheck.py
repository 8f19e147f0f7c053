"""Parity of vkgesture's interchange commands with PyTorch (issue 11's exact contracts):

1. a training checkpoint (`make-speaker` + `train`, or --checkpoint) loads into the PyTorch
   module of audio2gestures.py with load_state_dict(strict=True);
2. `vkgesture forward` on random features [128,29] and pose [59] equals the module's
   eval-mode output;
3. `vkgesture train-step --optimizer sgd|adam` on a random batch equals PyTorch's step
   (training-mode BatchNorm, loss = mean |y - target|, torch.optim.SGD / Adam with betas
   0.9, 0.999 and eps 1e-8): updated weights, running statistics and num_batches_tracked;
   the file it writes (vkgesture's bare state dict writer) loads strictly;
4. a state dict saved from PyTorch (with and without num_batches_tracked, and for a
   standing speaker's network) drives `vkgesture forward` to the module's output;
5. controls, which must fail: a state dict one weight off, steps with the learning rate 1 %
   off.

The steps' inputs are first moved off the kinks of L1 and (Leaky)ReLU (clear_kinks).
References are computed by the module in float64; PyTorch's own float32 result is shown
beside ours for scale. Exits 0 when every check holds, 1 on a mismatch (the report names
the tensor), 77 (CTest's skip code) when torch does not import."""

import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # the modules beside this script: no __pycache__ in the tree

try:
    import numpy as np
    import torch

    import audio2gestures as a2g
    import safetensors_numpy as st
except ImportError as missing:
    TORCH_MISSING = missing
else:
    TORCH_MISSING = None

SKIP = 77

# Tolerances, relative to the scale of the compared quantity (its largest magnitude).
FORWARD_TOL = 1e-5  # eval-mode output (measured: <= 2e-6)
GRAD_TOL = 1e-4  # a gradient through the whole network, per tensor
STAT_TOL = 1e-5  # running mean / variance, per tensor
KINK_MARGIN = 1e-4  # see clear_kinks
ADAM_EPS = 1e-8
# SGD's update has to dominate the weight it is added to, or float32 rounding of W + lr * g
# hides the gradient being compared.
SGD_LR = 1000.0
ADAM_LR = 1e-4


def run(vkgesture, *args):
    result = subprocess.run([vkgesture, *map(str, args)], capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"vkgesture {' '.join(map(str, args))} failed "
                           f"({result.returncode}): {result.stderr.strip()}")
    return result.stdout


def tensor_class(name):
    """The kind of layer a state_dict entry belongs to, for the per-class report."""
    leaf = name.rsplit(".", 1)[1]
    if ".bn." in name:
        return "batchnorm " + leaf
    if name.startswith("pose."):
        kind = "linear"
    elif name.startswith("audio.unet.up."):
        kind = "conv-transpose1d"
    elif name.startswith("audio.c"):
        kind = "conv2d"
    else:
        kind = "conv1d"
    return f"{kind} {leaf}"


class Report:
    def __init__(self):
        self.failures = []
        self.figures = {}

    def check(self, what, value, tolerance, detail=""):
        ok = bool(value <= tolerance)
        print(f"  {'ok  ' if ok else 'FAIL'} {what}: {value:.3g} (tolerance {tolerance:g}){detail}")
        if not ok:
            self.failures.append(what)
        return ok


def make_checkpoint(vkgesture, work, width):
    speaker = os.path.join(work, "speaker")
    run(vkgesture, "make-speaker", "--out", speaker, "--minutes", "0.5", "--seed", "3")
    checkpoint = os.path.join(work, "checkpoint.safetensors")
    run(vkgesture, "train", "--data", speaker, "--out", checkpoint, "--steps", "2", "--batch",
        "4", "--width", width, "--validate-every", "1000", "--seed", "5")
    return checkpoint


def load_strict(tensors):
    width, translation = a2g.config_of(tensors)
    module = a2g.Audio2Gestures(width, translation)
    module.load_state_dict(a2g.generator_state(tensors), strict=True)
    return module


def relative_max(ours, reference):
    scale = float(np.max(np.abs(reference)))
    error = float(np.max(np.abs(ours - reference)))
    return error / scale if scale > 0 else error, error, scale


def forward_check(vkgesture, module, work, rng, report, label, weights, control=False):
    """Our forward of `weights` against the module's; a control (weights that differ from the
    module's by one element) must be caught instead."""
    width = module.audio.c3.conv.out_channels
    features = rng.standard_normal((module.frames, 29)).astype(np.float32)
    pose = rng.standard_normal(module.body_outputs + 24).astype(np.float32)
    np.save(os.path.join(work, "F.npy"), features)
    np.save(os.path.join(work, "P.npy"), pose)
    out = os.path.join(work, "Y.npy")
    run(vkgesture, "forward", "--weights", weights, "--features", os.path.join(work, "F.npy"),
        "--initial-pose", os.path.join(work, "P.npy"), "--out", out)
    ours = np.load(out)
    if ours.dtype != np.float32 or ours.shape != (module.body_outputs + 34, module.frames):
        raise RuntimeError(f"{out}: {ours.dtype} {ours.shape}, expected float32 "
                           f"[{module.body_outputs + 34}, {module.frames}]")
    with torch.no_grad():
        f64 = module.double().eval()(torch.from_numpy(features).double()[None],
                                     torch.from_numpy(pose).double()[None])[0].numpy()
        f32 = module.float().eval()(torch.from_numpy(features)[None],
                                    torch.from_numpy(pose)[None])[0].numpy()
    rel, err, scale = relative_max(ours, f64)
    torch_rel = relative_max(f32, f64)[0]
    report.figures[f"forward ({label})"] = {"max_abs": err, "relative": rel, "scale": scale,
                                            "pytorch_f32_relative": torch_rel}
    if control:
        caught = rel > FORWARD_TOL
        print(f"  {'ok  ' if caught else 'FAIL'} control, {label}: {rel:.3g} "
              f"({'caught' if caught else 'missed'}: tolerance {FORWARD_TOL:g})")
        if not caught:
            report.failures.append(f"control {label}: the forward check missed it")
        return
    report.check(f"forward, {label}, width {width}: max |ours - f64| / max |y|", rel,
                 FORWARD_TOL, f"; max abs {err:.3g} at |y| <= {scale:.3g}; "
                 f"PyTorch f32 {torch_rel:.3g}")


def torch_step(module, batch, optimizer, lr, dtype):
    """PyTorch's reconstruction step on a copy of module in `dtype`; returns its state dict
    (numpy) after the step, the gradients and the loss before it."""
    model = copy.deepcopy(module).to(dtype).train()
    if optimizer == "sgd":
        opt = torch.optim.SGD(model.parameters(), lr=lr)
    else:
        opt = torch.optim.Adam(model.parameters(), lr=lr, betas=(0.9, 0.999), eps=ADAM_EPS)
    y = model(torch.from_numpy(batch["features"]).to(dtype),
              torch.from_numpy(batch["initial_pose"]).to(dtype))
    loss = torch.nn.functional.l1_loss(y, torch.from_numpy(batch["target"]).to(dtype))
    opt.zero_grad()
    loss.backward()
    grads = {k: p.grad.double().numpy().copy() for k, p in model.named_parameters()}
    opt.step()
    return {k: v.detach().numpy() for k, v in model.state_dict().items()}, grads, float(loss)


def clear_kinks(module, batch):
    """L1 and (Leaky)ReLU have kinks: where a pre-activation lies within float32 error of 0,
    or an output within it of its target, the subgradient float32 takes is a coin toss, and
    one toss moves a whole row of a weight's gradient (seen: hand.c1 channel 143 at a
    pre-activation of 2e-7 against a scale of 2.5). The check is made meaningful by moving
    the inputs off the kinks, in float64 and in forward order: each activated layer's bias is
    shifted per channel by the smallest amount that leaves every pre-activation at least
    KINK_MARGIN of the layer's scale from 0, and targets closer than that to the output are
    pushed away. Returns the largest bias shift relative to the layer's scale."""
    shifts = {}

    def nudge(name):
        def hook(layer, inputs, z):
            values = z.detach().transpose(0, 1).reshape(z.shape[1], -1).numpy()
            margin = KINK_MARGIN * float(np.max(np.abs(values)))
            shift = np.array([bias_shift(np.sort(row), margin) for row in values])
            shifts[name] = (shift, margin / KINK_MARGIN)
            view = [1, -1] + [1] * (z.dim() - 2)
            return z + torch.from_numpy(shift).to(z.dtype).reshape(view)
        return hook

    probe = copy.deepcopy(module).double().train()
    hooks = [layer.register_forward_hook(nudge(name)) for name, layer in activated(probe)]
    with torch.no_grad():
        y = probe(torch.from_numpy(batch["features"]).double(),
                  torch.from_numpy(batch["initial_pose"]).double()).numpy()
    for h in hooks:
        h.remove()
    with torch.no_grad():
        for name, layer in activated(module):
            layer.bias.add_(torch.from_numpy(shifts[name][0]).to(layer.bias.dtype))
    gap = batch["target"] - y
    margin = KINK_MARGIN * float(np.max(np.abs(y)))
    batch["target"] = np.where(np.abs(gap) < margin, y + np.copysign(margin, gap),
                               batch["target"]).astype(np.float32)
    return max(float(np.max(np.abs(s))) / scale for s, scale in shifts.values())


def activated(module):
    """The layers whose output goes through a (Leaky)ReLU: all but the pose encoder's last
    and the decoders' last."""
    kinds = (torch.nn.Conv1d, torch.nn.Conv2d, torch.nn.ConvTranspose1d, torch.nn.Linear)
    last = {"pose.l3", "face.c3", "body.c3", "hand.c3"}
    return [(n, m) for n, m in module.named_modules() if isinstance(m, kinds) and n not in last]


def bias_shift(values, margin):
    """The smallest s with |v + s| >= margin for every v of the sorted values."""
    if np.min(np.abs(values)) >= margin:
        return 0.0
    # -s must fall in a gap of the values, margin clear of both ends.
    lows = np.concatenate([[-np.inf], values + margin])
    highs = np.concatenate([values - margin, [np.inf]])
    open_gaps = lows < highs
    nearest = np.clip(0.0, lows[open_gaps], highs[open_gaps])
    return -float(nearest[np.argmin(np.abs(nearest))])


def update_error(ours, reference, before, grad, optimizer, lr):
    """The largest error of our updated tensor over what the check allows: float32 rounding
    of the stored result (2 ulp), plus for SGD GRAD_TOL of the largest update, for Adam what
    a gradient error of GRAD_TOL times the largest gradient does to lr * g / (|g| + eps)
    (step 1's update; its slope eps / (|g| + eps)^2 makes gradients near 0 sensitive).
    Returns (that ratio, the largest error relative to the largest update)."""
    ours = ours.astype(np.float64)
    error = np.abs(ours - reference)
    rounding = 2 * np.spacing(np.abs(reference).astype(np.float32)).astype(np.float64)
    delta = np.abs(reference - before)
    if "running_" in optimizer:
        allowed = STAT_TOL * np.max(np.abs(reference))
        scale = np.max(np.abs(reference))
    elif optimizer == "sgd":
        allowed = GRAD_TOL * np.max(delta)
        scale = np.max(delta)
    else:
        slack = GRAD_TOL * np.max(np.abs(grad))
        allowed = lr * np.minimum(2.0, slack * ADAM_EPS / (np.abs(grad) + ADAM_EPS) ** 2)
        allowed = allowed + GRAD_TOL * lr
        scale = lr
    ratio = float(np.max(error / (allowed + rounding)))
    return ratio, float(np.max(error)) / scale if scale > 0 else float(np.max(error))


def step_check(vkgesture, module, work, rng, report, optimizer, lr, n):
    width = module.audio.c3.conv.out_channels
    outputs = module.body_outputs + 34
    batch = {
        "features": rng.standard_normal((n, module.frames, 29)).astype(np.float32),
        "initial_pose": rng.standard_normal((n, module.body_outputs + 24)).astype(np.float32),
        "target": rng.standard_normal((n, outputs, module.frames)).astype(np.float32),
    }
    module = copy.deepcopy(module)
    shift = clear_kinks(module, batch)
    batch_path = os.path.join(work, "batch.npz")
    np.savez(batch_path, **batch)
    weights = os.path.join(work, "step_in.safetensors")
    before = {k: v.numpy().copy() for k, v in module.state_dict().items()}
    st.save(weights, before)
    out = os.path.join(work, f"step_{optimizer}.safetensors")

    def ours_step(step_lr):
        run(vkgesture, "train-step", "--weights", weights, "--batch", batch_path, "--optimizer",
            optimizer, "--lr", repr(step_lr), "--out", out)
        return st.load(out)[0]

    ours = ours_step(lr)
    # The file train-step writes is vkgesture's bare state dict: PyTorch must take it.
    load_strict(ours)
    f64, grads, loss = torch_step(module, batch, optimizer, lr, torch.float64)
    f32, _, _ = torch_step(module, batch, optimizer, lr, torch.float32)

    print(f"  {optimizer} step, width {width}, batch {n}, lr {lr:g}, loss {loss:.6f} "
          f"(biases moved off the kinks by <= {shift:.2g} of their layer's scale):")
    classes = compare_step(ours, f64, f32, before, grads, optimizer, lr)
    figures = {}
    unit = "lr" if optimizer == "adam" else "of the largest update"
    for cls, rows in sorted(classes.items()):
        worst = max(rows, key=lambda r: r[1])
        ratio = max(r[0] for r in rows)
        torch_worst = max(r[3] for r in rows)
        what = "of the largest value" if "running" in cls or "tracked" in cls else unit
        figures[cls] = {"error": worst[1], "tensor": worst[2], "pytorch_f32": torch_worst,
                        "tensors": len(rows), "of_allowance": ratio}
        report.check(f"{optimizer} {cls} ({len(rows)} tensors)", ratio, 1.0,
                     f" of the allowance; max error {worst[1]:.3g} {what} at {worst[2]}; "
                     f"PyTorch f32 {torch_worst:.3g}")
    report.figures[f"{optimizer} step"] = figures

    # The check must see a learning rate 1 % off (0.1 % of Adam's 1e-4 on a BatchNorm weight near
    # 1 is below float32 resolution).
    control = compare_step(ours_step(lr * 1.01), f64, f32, before, grads, optimizer, lr)
    missed = [cls for cls, rows in control.items()
              if "running" not in cls and "tracked" not in cls and max(r[0] for r in rows) <= 1]
    print(f"  {'FAIL' if missed else 'ok  '} control, {optimizer} with lr x 1.01: "
          + (f"missed in {', '.join(missed)}" if missed else "caught in every weight class"))
    if missed:
        report.failures.append(f"control {optimizer} lr x 1.01 missed in {missed}")


def compare_step(ours, f64, f32, before, grads, optimizer, lr):
    """Per tensor class: (share of the allowance, error, tensor, PyTorch float32's error)
    rows, one per tensor."""
    classes = {}
    for name, reference in f64.items():
        if name.endswith("num_batches_tracked"):
            counted = int(ours[name]) == int(reference)
            classes.setdefault("batchnorm num_batches_tracked", []).append(
                (0.0 if counted else np.inf, abs(int(ours[name]) - int(reference)), name, 0.0))
            continue
        kind = "running_stat" if "running_" in name else optimizer
        old = before[name].astype(np.float64)
        ratio, error = update_error(ours[name], reference, old, grads.get(name), kind, lr)
        _, torch_error = update_error(f32[name], reference, old, grads.get(name), kind, lr)
        classes.setdefault(tensor_class(name), []).append((ratio, error, name, torch_error))
    return classes


def random_running_stats(module, rng):
    """Eval mode reads the running statistics: make them unlike the defaults (0 and 1)."""
    with torch.no_grad():
        for layer in module.modules():
            if isinstance(layer, (torch.nn.BatchNorm1d, torch.nn.BatchNorm2d)):
                c = layer.num_features
                layer.running_mean.copy_(torch.from_numpy(rng.normal(0, 0.3, c)))
                layer.running_var.copy_(torch.from_numpy(rng.uniform(0.5, 2.0, c)))
                layer.weight.copy_(torch.from_numpy(rng.uniform(0.5, 1.5, c)))
                layer.bias.copy_(torch.from_numpy(rng.normal(0, 0.1, c)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--vkgesture", required=True, help="the vkgesture binary")
    parser.add_argument("--checkpoint", help="a training checkpoint (default: train one)")
    parser.add_argument("--width", type=int, default=256, help="network width when training")
    parser.add_argument("--batch", type=int, default=4, help="windows of the train-step batch")
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--json", help="write the measured errors here")
    args = parser.parse_args()
    if TORCH_MISSING:
        print(f"skipped: PyTorch does not import in {sys.executable} ({TORCH_MISSING})")
        return SKIP
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    report = Report()
    with tempfile.TemporaryDirectory(prefix="vkg_crosscheck_") as work:
        checkpoint = args.checkpoint or make_checkpoint(args.vkgesture, work, str(args.width))
        tensors, _ = st.load(checkpoint)
        module = load_strict(tensors)
        print(f"{checkpoint}: {len(a2g.generator_state(tensors))} generator tensors, "
              f"{sum(p.numel() for p in module.parameters())} parameters, "
              "load_state_dict(strict=True) ok")
        forward_check(args.vkgesture, module, work, rng, report, "trained checkpoint",
                      checkpoint)
        for optimizer, lr in (("sgd", SGD_LR), ("adam", ADAM_LR)):
            step_check(args.vkgesture, module, work, rng, report, optimizer, lr, args.batch)

        fresh = a2g.Audio2Gestures(module.audio.c3.conv.out_channels,
                                   module.body_outputs == 38)
        random_running_stats(fresh, rng)
        state = {k: v.numpy() for k, v in fresh.state_dict().items()}
        for counters in (True, False):
            path = os.path.join(work, "pytorch_state_dict.safetensors")
            st.save(path, {k: v for k, v in state.items()
                           if counters or not k.endswith("num_batches_tracked")})
            label = "PyTorch state dict" + ("" if counters else " without num_batches_tracked")
            forward_check(args.vkgesture, fresh, work, rng, report, label, path)
        # The check must see one changed weight.
        changed, name = dict(state), "audio.unet.down.0.conv.weight"
        changed[name] = state[name].copy()
        changed[name][0, 0, 0] += 1e-2
        path = os.path.join(work, "changed_state_dict.safetensors")
        st.save(path, changed)
        forward_check(args.vkgesture, fresh, work, rng, report, f"{name}[0,0,0] + 1e-2", path,
                      control=True)
        # A standing speaker's network: body 38 outputs, pose 62.
        standing = a2g.Audio2Gestures(module.audio.c3.conv.out_channels, translation=True)
        random_running_stats(standing, rng)
        path = os.path.join(work, "standing_state_dict.safetensors")
        st.save(path, {k: v.numpy() for k, v in standing.state_dict().items()})
        forward_check(args.vkgesture, standing, work, rng, report,
                      "PyTorch state dict, standing (translation)", path)

    if args.json:
        with open(args.json, "w") as f:
            json.dump(report.figures, f, indent=1, default=float)
    if report.failures:
        print("mismatches:\n  " + "\n  ".join(report.failures))
        return 1
    print("every check holds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
