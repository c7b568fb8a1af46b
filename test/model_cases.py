"""Parameter sets shared by the model tests (SI), built from the shipped configs."""

import dataclasses
from pathlib import Path

from purvis_ros.config import load

CONFIG = Path(__file__).resolve().parent.parent / 'config'


def shipped(name, **changes):
    """Return the Parameters of ``config/<name>.yaml`` with fields replaced by ``changes``."""
    params, _ = load(CONFIG / f'{name}.yaml')
    return dataclasses.replace(params, **changes)
