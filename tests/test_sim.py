"""docs/model.md 7: the loop, its stops with reasons, determinism, and the no-JIT path."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from teleop_gym.simulation.build import build


def test_same_config_same_run_bit_for_bit():
    a = build({"controller": "umif"}, warn=False).run(1.0)
    b = build({"controller": "umif"}, warn=False).run(1.0)
    assert np.array_equal(a.log, b.log)


def test_reset_restores_the_initial_run():
    sim = build(warn=False)
    first = sim.run(0.5).log
    sim.reset()
    assert np.array_equal(first, sim.run(0.5).log)


@pytest.mark.kernels
def test_a_run_into_the_workspace_boundary_stops_with_its_reason_and_no_nan():
    # a constant outward push drives the assist-off target out of reach
    sim = build(
        {
            "velocity_field": {"gamma": 0.0},
            "operator": {"type": "constant", "constant": {"force": [20.0, 20.0]}},
            "world": {"type": "free"},
        },
        warn=False,
    )
    result = sim.run(10.0)
    assert result.reason == "workspace_boundary"
    assert 0 < result.t_end < 10.0
    assert np.all(np.isfinite(result.log))
    assert np.all(np.isfinite(sim.y))
    assert sim.advance(10) == 0  # a stopped run stays stopped


@pytest.mark.kernels
def test_a_non_finite_input_stops_the_run_without_nan_output():
    sim = build(warn=False)
    sim.advance(100)
    sim.set_hand_force([np.nan, 0.0])
    log = np.full((50, sim.log_width), -7.0)
    done = sim.advance(50, log)
    assert sim.reason == "non_finite"
    assert done == 0
    assert np.all(np.isfinite(sim.y))


@pytest.mark.kernels
def test_a_runaway_state_stops_the_run():
    sim = build({"max_joint_speed": 0.5}, warn=False)
    result = sim.run(5.0)
    assert result.reason == "runaway"
    assert np.all(np.isfinite(result.log))


@pytest.mark.kernels
def test_spsd_target_outside_the_workspace_is_reported():
    sim = build(
        {
            "controller": "spsd",
            "velocity_field": {"gamma": 0.0},
            "operator": {"type": "constant", "constant": {"force": [30.0, 0.0]}},
            "world": {"type": "free"},
        },
        warn=False,
    )
    result = sim.run(10.0)
    assert result.reason in ("target_unreachable", "workspace_boundary")
    assert np.all(np.isfinite(result.log))


SCRIPT = """
import json, numpy as np
from teleop_gym.simulation.build import build
out = {}
for c in ("mif", "umif", "spsd"):
    r = build({"controller": c}, warn=False).run(0.3)
    out[c] = r.log[-1].tolist()
print(json.dumps(out))
"""


def test_the_loop_runs_without_jit_and_agrees_with_the_compiled_loop():
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    plain = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, check=True
    )
    compiled = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True
    )
    a, b = json.loads(plain.stdout), json.loads(compiled.stdout)
    for name in a:
        assert np.allclose(a[name], b[name], rtol=1e-9, atol=1e-9), name


NO_SCIPY = """
import sys
sys.modules["scipy"] = None  # as on a machine without SciPy
from teleop_gym.model.arms import zas_arm
from teleop_gym.controllers import make_controller
from teleop_gym.papers.tracking import track
log = track(zas_arm(), make_controller("spsd"), [0.7, 0, 1, 1, 1, 1, 0, 1.5], 0.05)
print("ok", len(log))
"""

# what numba hands to SciPy's BLAS when it meets it on 2-D arrays in a kernel
_SCIPY_ROUTES = {"linalg", "dot", "matmul", "vdot", "inner", "outer", "kron", "tensordot"}


def _kernel_functions():
    """(module, function) of every kernel source: decorated with ``kernel``, or handed
    to ``kernel`` / ``parallel_kernel`` / ``bind`` (the loops' bound sources)."""
    import ast
    from pathlib import Path

    root = Path(__file__).parents[1] / "teleop_gym"
    for path in sorted(root.rglob("*.py")):
        tree = ast.parse(path.read_text())
        handed = {
            a.id
            for node in ast.walk(tree)
            if isinstance(node, ast.Call)
            and getattr(node.func, "id", None) in ("kernel", "parallel_kernel", "bind")
            for a in node.args[:1]
            if isinstance(a, ast.Name)
        }
        for node in ast.walk(tree):
            if not isinstance(node, ast.FunctionDef):
                continue
            names = {
                getattr(d.func if isinstance(d, ast.Call) else d, "id", None)
                for d in node.decorator_list
            }
            if "kernel" in names or "parallel_kernel" in names or node.name in handed:
                yield path.relative_to(root).as_posix(), node


def test_no_kernel_routes_through_scipy():
    """A kernel that used ``@`` or ``np.linalg`` / ``np.dot`` would need SciPy, which
    nobody declares. Every compile of the README's test command runs without SciPy
    too (teleop_gym.app.warmup hides it in its pool), so such a kernel fails there."""
    import ast

    found, offending = 0, []
    for module, function in _kernel_functions():
        found += 1
        for node in ast.walk(function):
            if isinstance(node, ast.BinOp) and isinstance(node.op, ast.MatMult):
                offending.append(f"{module}:{node.lineno} {function.name}: @")
            if isinstance(node, ast.Attribute) and node.attr in _SCIPY_ROUTES:
                offending.append(f"{module}:{node.lineno} {function.name}: .{node.attr}")
    assert found > 50, found  # the scan sees the kernels
    assert offending == []


def test_the_scan_finds_a_matrix_product_in_a_kernel(tmp_path):
    import ast

    source = "@kernel\ndef f(a, b):\n    return np.linalg.solve(a, b) + a @ b\n"
    function = ast.parse(source).body[0]
    hits = [
        n
        for n in ast.walk(function)
        if (isinstance(n, ast.BinOp) and isinstance(n.op, ast.MatMult))
        or (isinstance(n, ast.Attribute) and n.attr in _SCIPY_ROUTES)
    ]
    assert len(hits) == 2


def test_the_compile_pool_hides_scipy():
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            "from teleop_gym.app.warmup import _prepare_process\n_prepare_process()\n"
            "try:\n    import scipy\nexcept ImportError:\n    print('hidden')\n",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.split() == ["hidden"]


def test_kernels_compile_and_run_without_scipy(tmp_path):
    """A fresh compile without SciPy (the [ZAS] tracking path: the arms' dynamics and
    SP-SD+'s joint-space terms); the teleoperator loops compile without it in the
    warm-up of every parallel test run."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "TELEOP_GYM_QUIET": "1"}
    env.pop("NUMBA_DISABLE_JIT", None)
    out = subprocess.run([sys.executable, "-c", NO_SCIPY], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split() == ["ok", "20"]


INLINED = """
import hashlib, re, sys
import numpy as np
from numba import njit
if sys.argv[1] == "shared":
    from teleop_gym.core.jit import share_scope_copies
    assert share_scope_copies()
from numba.core import ir
copies = [0]
original = ir.Var.__deepcopy__
def counted(var, memo):
    copies[0] += 1
    return original(var, memo)
ir.Var.__deepcopy__ = counted

@njit(inline="always")
def leaf(a, level):
    s = 0.0
    for j in range(a.shape[0]):
        if a[j] > level:
            s += a[j] * 2.0
        else:
            s -= a[j]
    return s

@njit(inline="always")
def middle(a, b):
    x = leaf(a, 0.1) + leaf(b, 0.2)
    if x > 0:
        x += leaf(a[0:2], 0.3)
    return x

@njit(cache=False)
def top(a, b):
    t = 0.0
    for k in range(3):
        t += middle(a, b) - middle(b, a)
    return t

value = top(np.linspace(-1, 1, 5), np.linspace(0, 2, 5))
text = re.sub(r"0x[0-9a-f]+", "ADDRESS", top.inspect_llvm(top.signatures[0]))
print(value, hashlib.sha1(text.encode()).hexdigest(), copies[0])
"""


def test_the_compile_pools_inliner_makes_the_same_machine_code():
    """share_scope_copies (the compile pool's inliner) on the numba this suite runs
    on: installed, far fewer variables copied, and the same LLVM IR as numba's own
    inliner (up to the addresses of runtime objects) for a kernel with nested inlined
    callees, loops and branches."""
    import numba

    if numba.config.DISABLE_JIT:
        pytest.skip("compiles kernels")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_DISABLE_JIT"}
    env["TELEOP_GYM_QUIET"] = "1"
    runs = {}
    for mode in ("numba", "shared"):
        out = subprocess.run(
            [sys.executable, "-c", INLINED, mode], env=env, capture_output=True, text=True
        )
        assert out.returncode == 0, out.stderr[-2000:]
        runs[mode] = out.stdout.split()
    assert runs["shared"][:2] == runs["numba"][:2]
    assert float(runs["numba"][0]) == 1.5
    # the variables copied while inlining: each copy of a callee's blocks copies its
    # scope once, not once a block (16,032 -> 2,196 on numba 0.68)
    assert 4 * int(runs["shared"][2]) < int(runs["numba"][2])
