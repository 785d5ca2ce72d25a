#!/usr/bin/env python3
"""Bounded mutation fuzzer of `drillsim check` over the shipped configs.

Each mutation edits one line of a shipped config the way a user's typo would (an extreme or wrong-typed number,
a deleted or duplicated line, a misspelt key or plugin, a truncated file) and runs `drillsim check` on it. The
check must exit 0 (the config is fine) or 2 (refused, with a message), and never die of a signal or hang: a
config either runs or is refused up front. Deterministic: the same seed gives the same mutations.

usage: fuzz_check.py DRILLSIM CONFIG_DIR [--mutations N] [--seed S] [--timeout SECONDS]
"""
import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile

EXTREME_NUMBERS = ["0", "-1", "0.0", "-0.0", "1e308", "-1e308", "1e-308", "5e-324", "1e-300", "1e300",
                   "9223372036854775807", "-9223372036854775808", "nan", "inf", "-inf", "1e12", "3.5", "2"]
WRONG_TYPES = ['"text"', "true", "[1, 2]", "{ a = 1 }", '""', "[]"]
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d*)?([eE][-+]?\d+)?(?![\w.])")


def mutate(lines, rng):
    """Returns (description, new lines)."""
    lines = list(lines)
    editable = [i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")]
    i = rng.choice(editable)
    line = lines[i]
    kind = rng.randrange(8)
    if kind <= 2 and NUMBER.search(line.split("#")[0]):
        matches = list(NUMBER.finditer(line.split("#")[0]))
        m = rng.choice(matches)
        value = rng.choice(EXTREME_NUMBERS)
        lines[i] = line[: m.start()] + value + line[m.end():]
        return f"line {i + 1}: number -> {value}", lines
    if kind == 3 and "=" in line:
        key, _, _ = line.partition("=")
        value = rng.choice(WRONG_TYPES + EXTREME_NUMBERS)
        lines[i] = f"{key}= {value}"
        return f"line {i + 1}: value -> {value}", lines
    if kind == 4:
        del lines[i]
        return f"line {i + 1}: deleted", lines
    if kind == 5:
        lines.insert(i, line)
        return f"line {i + 1}: duplicated", lines
    if kind == 6 and "=" in line:
        key, eq, rest = line.partition("=")
        stripped = key.strip()
        if len(stripped) > 2:
            j = rng.randrange(len(stripped))
            typo = stripped[:j] + stripped[j + 1:]
            lines[i] = key.replace(stripped, typo) + eq + rest
            return f"line {i + 1}: key {stripped} -> {typo}", lines
    if kind == 7 and '"' in line:
        lines[i] = re.sub(r'"[^"]*"', '"' + rng.choice(["zzz", "", "../x", "coulomb", "gaussian", "white_noise",
                                                             "survey", "rest", "field"]) + '"', line, count=1)
        return f"line {i + 1}: string changed", lines
    cut = rng.randrange(1, len(lines) + 1)
    return f"truncated after line {cut}", lines[:cut]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("drillsim")
    parser.add_argument("configs")
    parser.add_argument("--mutations", type=int, default=300)
    parser.add_argument("--seed", type=int, default=20261217)
    parser.add_argument("--timeout", type=float, default=30.0)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    configs = sorted(os.path.join(args.configs, f) for f in os.listdir(args.configs) if f.endswith(".toml"))
    work = tempfile.mkdtemp(prefix="drillsim-fuzz-")
    failures = []
    counts = {0: 0, 2: 0}
    try:
        for n in range(args.mutations):
            config = configs[n % len(configs)]
            with open(config) as f:
                lines = f.read().split("\n")
            what, mutated = mutate(lines, rng)
            # Beside the original, so relative `file` parameters and plugin paths resolve as they would.
            target = os.path.join(work, os.path.basename(config))
            for extra in os.listdir(args.configs):
                if not extra.endswith(".toml") and not os.path.exists(os.path.join(work, extra)):
                    src = os.path.join(args.configs, extra)
                    (shutil.copytree if os.path.isdir(src) else shutil.copy)(src, os.path.join(work, extra))
            with open(target, "w") as f:
                f.write("\n".join(mutated))
            try:
                result = subprocess.run([args.drillsim, "check", target], capture_output=True, text=True,
                                        timeout=args.timeout, cwd=work)
                code = result.returncode
            except subprocess.TimeoutExpired:
                failures.append(f"{os.path.basename(config)} ({what}): check took over {args.timeout} s")
                continue
            if code in counts:
                counts[code] += 1
                if code == 2 and "error" not in result.stderr:
                    failures.append(f"{os.path.basename(config)} ({what}): exit 2 without a message")
            else:
                reason = f"signal {signal.Signals(-code).name}" if code < 0 else f"exit {code}"
                failures.append(f"{os.path.basename(config)} ({what}): {reason}\n{result.stderr[-2000:]}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{args.mutations} mutations of {len(configs)} configs: {counts[0]} accepted, {counts[2]} refused, "
          f"{len(failures)} failures")
    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
