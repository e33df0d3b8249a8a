#!/usr/bin/python3
"""Train the paper's LSTM (Dasgupta et al. 2021: 1 x 50 units, dense 1, Adam 0.01, batch 50,
100 epochs, MAE) with PyTorch and with gnssguard on the same label.h5, in one command, and print
the times, their ratios and each one's test MAE / RMSE / max.

Four timings, so that like is compared with like:
  gnssguard loop     bench_train_label: the training loop alone (data already in memory)
  pytorch loop       the same loop in PyTorch: per epoch, a shuffled pass of batches of 50, each
                     forward (LSTM over the window, dense layer), L1 loss, backward, Adam step;
                     then the validation loss, keeping the best epoch's weights (as gnssguard's
                     keep_best). Data loading and `import torch` are outside the timer.
  gnssguard process  `gnssguard-train --label L --out M` as a user runs it: process start, reading
                     label.h5, training, writing model.h5 with its provenance
  pytorch process    this script run again with --pytorch-only: interpreter start, import torch,
                     reading label.h5, training, scoring the test split

Run with Debian's python3 (it has torch): /usr/bin/python3 bench/compare_pytorch.py ...
  --label runs/paper/label.h5      an existing label.h5 (docs/hdf5-schema.md layout)
  --synthetic OUT.h5               write a synthetic label.h5 of the paper's size first, use it
  --exe build/bin/bench_train_label  --train-exe build/bin/gnssguard-train
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import torch


def write_synthetic_label(path, seed):
    """Paper-sized table (4500 train, 1487 validation, 1000 test) of plausible highway features;
    the step is speed x 0.1 s with a little steering and acceleration effect and noise."""
    rng = np.random.default_rng(seed)
    count = 4500 + 1487 + 1000
    speed = rng.uniform(5.0, 35.0, count)
    steering = rng.normal(0.0, 5.0, count)
    accel = rng.normal(0.0, 0.8, count)
    target = 0.1 * speed + 0.005 * accel - 1e-4 * np.abs(steering) + rng.normal(0.0, 0.005, count)
    features = np.stack([speed, steering, accel], axis=1)
    split = np.concatenate([np.zeros(4500), np.ones(1487), np.full(1000, 2)]).astype(np.int64)
    with h5py.File(path, "w") as f:
        d = f.create_dataset("/samples/features", data=features)
        d.attrs["names"] = np.array([b"can_speed_mps", b"steering_deg", b"accel_forward_mps2"])
        f.create_dataset("/samples/target_step_m", data=target)
        f.create_dataset("/samples/split", data=split)
        f.create_dataset("/samples/segment", data=np.zeros(count, dtype=np.int64))
        f.create_dataset("/normalization/min", data=features[split == 0].min(axis=0))
        f.create_dataset("/normalization/max", data=features[split == 0].max(axis=0))


def load_label(path):
    with h5py.File(path, "r") as f:
        features = f["/samples/features"][()]
        target = f["/samples/target_step_m"][()]
        split = f["/samples/split"][()]
        low = f["/normalization/min"][()]
        high = f["/normalization/max"][()]
    span = np.where(high > low, high - low, 1.0)
    x = ((features - low) / span).astype(np.float32)
    y = target.astype(np.float32)
    return [(x[split == s], y[split == s]) for s in (0, 1, 2)]


class Net(torch.nn.Module):
    def __init__(self, features, units):
        super().__init__()
        self.lstm = torch.nn.LSTM(features, units, batch_first=True)
        self.dense = torch.nn.Linear(units, 1)

    def forward(self, x):  # x: batch x window(1) x features
        out, _ = self.lstm(x)
        return self.dense(out[:, -1, :]).squeeze(-1)


def train_pytorch(splits, epochs, seed, threads):
    torch.set_num_threads(threads)
    torch.manual_seed(seed)
    (xt, yt), (xv, yv), (xs, ys) = [(torch.from_numpy(x).unsqueeze(1), torch.from_numpy(y)) for x, y in splits]
    net = Net(xt.shape[2], 50)
    optimiser = torch.optim.Adam(net.parameters(), lr=0.01, eps=1e-7)  # Keras epsilon, as ours
    loss_fn = torch.nn.L1Loss()
    generator = torch.Generator().manual_seed(seed)
    best, best_state = float("inf"), None
    start = time.perf_counter()
    for _ in range(epochs):
        net.train()
        order = torch.randperm(len(xt), generator=generator)
        for begin in range(0, len(xt), 50):
            batch = order[begin:begin + 50]
            optimiser.zero_grad()
            loss = loss_fn(net(xt[batch]), yt[batch])
            loss.backward()
            optimiser.step()
        net.eval()
        with torch.no_grad():
            validation = loss_fn(net(xv), yv).item()
        if validation < best:  # keep best, as gnssguard's keep_best
            best, best_state = validation, {k: v.clone() for k, v in net.state_dict().items()}
    seconds = time.perf_counter() - start
    net.load_state_dict(best_state)
    with torch.no_grad():
        error = (net(xs) - ys).abs().numpy().astype(np.float64)
    return {"tool": "pytorch", "train_seconds": seconds, "test_mae_m": error.mean(),
            "test_rmse_m": float(np.sqrt((error ** 2).mean())), "test_max_m": error.max()}


def find_exe(given, name):
    if given:
        return given
    here = os.path.dirname(os.path.abspath(__file__))
    for build in ("build", "build-model-bench", "build-release"):
        candidate = os.path.join(here, "..", build, "bin", name)
        if os.path.exists(candidate):
            return candidate
    sys.exit(f"{name} not found; build it (make build, GNSSGUARD_BUILD_BENCH=ON) or pass its path")


def timed_process(command, env):
    """Wall time of a whole child process, and its stdout."""
    start = time.perf_counter()
    completed = subprocess.run(command, check=True, capture_output=True, text=True, env=env)
    return time.perf_counter() - start, completed.stdout


def train_stage_process(train_exe, label, epochs, seed, threads, env):
    """gnssguard's train stage on `label` with the paper's [train] table, timed as a whole process."""
    with tempfile.TemporaryDirectory(prefix="compare_pytorch_") as folder:
        manifest = os.path.join(folder, "train.toml")
        with open(manifest, "w") as f:
            f.write("[train]\nhidden_units = [50]\nwindow = 1\nbatch_size = 50\nlearning_rate = 0.01\n"
                    f"loss = \"mae\"\ninit = \"keras\"\nepochs = {epochs}\nseed = {seed}\n")
        seconds, _ = timed_process([train_exe, "--manifest", manifest, "--label", label,
                                    "--out", os.path.join(folder, "model.h5"), "--threads", str(threads)], env)
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--label", help="existing label.h5")
    source.add_argument("--synthetic", metavar="OUT.h5", help="generate a synthetic label.h5 here and use it")
    parser.add_argument("--exe", help="path of bench_train_label")
    parser.add_argument("--train-exe", help="path of gnssguard-train")
    parser.add_argument("--pytorch-only", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--epochs", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=2, help="torch.set_num_threads and OMP_NUM_THREADS")
    args = parser.parse_args()
    label = args.label
    if args.synthetic:
        write_synthetic_label(args.synthetic, args.seed)
        label = args.synthetic
    if args.pytorch_only:
        train_pytorch(load_label(label), args.epochs, args.seed, args.threads)
        return
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    _, ours_out = timed_process([find_exe(args.exe, "bench_train_label"), label, "--epochs", str(args.epochs),
                                 "--seed", str(args.seed)], env)
    ours = json.loads(ours_out.strip().splitlines()[-1])
    theirs = train_pytorch(load_label(label), args.epochs, args.seed, args.threads)
    ours_process_s = train_stage_process(find_exe(args.train_exe, "gnssguard-train"), label, args.epochs, args.seed,
                                         args.threads, env)
    theirs_process_s, _ = timed_process([sys.executable, os.path.abspath(__file__), "--label", label, "--pytorch-only",
                                         "--epochs", str(args.epochs), "--seed", str(args.seed),
                                         "--threads", str(args.threads)], env)
    print(f"label: {label}  epochs: {args.epochs}  threads: {args.threads}  torch {torch.__version__}")
    print(f"{'':10}{'loop s':>10}{'process s':>11}{'test MAE m':>12}{'RMSE m':>10}{'max m':>10}")
    for row, process_s in ((ours, ours_process_s), (theirs, theirs_process_s)):
        print(f"{row['tool']:10}{row['train_seconds']:10.3f}{process_s:11.3f}{row['test_mae_m']:12.5f}"
              f"{row['test_rmse_m']:10.5f}{row['test_max_m']:10.5f}")
    print(f"speed-up (pytorch / gnssguard): training loop {theirs['train_seconds'] / ours['train_seconds']:.1f}x, "
          f"whole process {theirs_process_s / ours_process_s:.1f}x")
    print(json.dumps({"gnssguard": dict(ours, process_seconds=ours_process_s),
                      "pytorch": dict({k: float(v) if k != "tool" else v for k, v in theirs.items()},
                                      process_seconds=theirs_process_s)}))


if __name__ == "__main__":
    main()
