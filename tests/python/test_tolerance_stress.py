"""A slice of tools/tolerance_stress.py in CI: a 100-bus generated feeder, every control
and every event kind, at rtol 1e-6, 1e-9 and 1e-12 (atol = rtol × 1e-2). Every run
completes, and the final states at 1e-9 and 1e-12 agree to 1e-7 (the variables but the
angles, and the angle differences across the lines)."""
import os
import sys

import pytest

import kron

SOURCE = os.environ["KRON_TEST_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SOURCE, "tools"))
import tolerance_stress  # noqa: E402


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    folder = str(tmp_path_factory.mktemp("feeders"))
    path = tolerance_stress.feeder(os.environ["KRON_TEST_BINARY"], 100, 4, folder)
    return kron.Network.read(path), path


@pytest.mark.parametrize("control,event", list(tolerance_stress.cases()))
def test_every_tolerance_completes_and_tight_runs_agree(generated, control, event):
    net, path = generated
    ok, message = tolerance_stress.compare(kron, net, path, control, event)
    assert ok, message
