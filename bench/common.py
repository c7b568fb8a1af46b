"""Shared helpers of the benchmarks: the machine they ran on and the configs they load."""

import glob
import os
import platform
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG_DIR = os.path.join(REPO, 'config')


def cpu_model():
    """Return the CPU model name from /proc/cpuinfo (or the platform's guess)."""
    try:
        with open('/proc/cpuinfo', encoding='utf-8') as stream:
            for line in stream:
                if line.startswith('model name'):
                    return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or 'unknown'


def machine_lines():
    """Return printable lines naming the machine: CPU, cores, memory, OS, Python."""
    mem = 'unknown'
    try:
        with open('/proc/meminfo', encoding='utf-8') as stream:
            kib = int(stream.readline().split()[1])
        mem = f'{kib / 2**20:.1f} GiB'
    except (OSError, ValueError, IndexError):
        pass
    return [
        f'machine: {cpu_model()}, {os.cpu_count()} cores, {mem}',
        f'os:      {platform.system()} {platform.release()} ({platform.machine()})',
        f'python:  {platform.python_implementation()} {sys.version.split()[0]}'
        f' ({sys.executable})',
        f'load:    {load_average()} (1, 5, 15 min) at the start: other work shares the cores',
    ]


def load_average():
    """Return the load averages of /proc/loadavg as text."""
    try:
        with open('/proc/loadavg', encoding='utf-8') as stream:
            return ' '.join(stream.read().split()[:3])
    except OSError:
        return 'unknown'


def print_machine():
    """Print the machine lines and a blank line."""
    for line in machine_lines():
        print(line)
    print()


def config_paths():
    """Return the shipped config files (config/*.yaml), sorted by name."""
    return sorted(glob.glob(os.path.join(CONFIG_DIR, '*.yaml')))


def load_configs():
    """Return [(name, Parameters)] for every shipped config that loads; print the others."""
    from purvis_ros import config
    out = []
    for path in config_paths():
        name = os.path.splitext(os.path.basename(path))[0]
        try:
            params, _ = config.load(path)
        except ValueError as exc:
            print(f'note: {name}: does not load, skipped: {exc}')
            continue
        out.append((name, params))
    return out


def stats(values):
    """Return (mean, p50, p99, max) of ``values`` (numpy percentiles, linear)."""
    import numpy as np
    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return (float('nan'),) * 4
    return (float(a.mean()), float(np.percentile(a, 50)), float(np.percentile(a, 99)),
            float(a.max()))
