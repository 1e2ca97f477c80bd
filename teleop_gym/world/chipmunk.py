"""Chipmunk from compiled code: a pymunk scene's ticks in one kernel call.

A pymunk scene exchanges forces with the slave every tick (:mod:`.pymunk_scene`):
the proxy's state sets the tick's force law, the controller's loop runs the tick,
the proxy receives the coupling's opposite force and the space is stepped.  Done
from Python that is ~25 us a tick of calls into pymunk and numba; here the same
calls into Chipmunk (the C library under pymunk) are made from one compiled loop
per step, so a tick costs the loop's tick plus Chipmunk's own work.

How: numba calls C functions through their addresses (pymunk's cffi library
exports Chipmunk's functions), declared by small intrinsics below.  A ``cpVect``
(two doubles) is passed and returned in two floating-point registers on the
System V (Linux, macOS x86-64) and AArch64 calling conventions, which these
declarations assume; on Windows, and if a round trip at first use does not give
pymunk's own answers bit for bit, :func:`bridge` returns None and the scenes keep
their Python tick (the same calls, the same values).  Contacts are read by a
compiled callback of ``cpBodyEachArbiter`` (Chipmunk's own order of the proxy's
arbiters, as pymunk's ``each_arbiter``).

Only addresses cross into the kernels (as integers, at run time), so the kernels
are cached on disk like the rest.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from teleop_gym.core.jit import _cache_location, kernel
from teleop_gym.model.loop import L_XS, L_XS_DOT, STATUS_OK, bind, derived_loop

# -- the scene's state, one float64 vector the kernel and Python share -----------------
C_STIFFNESS, C_DAMPING, C_DT = 0, 1, 2  # k_v, b_v, the tick
C_FORCE = 3  # the coupling force on the slave of the last tick (2)
C_CONTACT = 5  # the contact force on the proxy of the last tick, impulses / dt (2)
C_PENETRATION, C_MAX_PENETRATION = 7, 8  # deepest contact of the last tick, since reset
SCENE_SIZE = 9
# -- the addresses, one int64 vector: the space, the proxy, Chipmunk's functions ----
A_SPACE, A_BODY, A_STEP, A_GET_POSITION, A_GET_VELOCITY, A_SET_FORCE = 0, 1, 2, 3, 4, 5
A_EACH_ARBITER, A_VISIT, A_IMPULSE, A_COUNT, A_DEPTH, A_SCENE = 6, 7, 8, 9, 10, 11
ADDRESS_SIZE = 12
_FUNCTIONS = {
    A_STEP: "cpSpaceStep",
    A_GET_POSITION: "cpBodyGetPosition",
    A_GET_VELOCITY: "cpBodyGetVelocity",
    A_SET_FORCE: "cpBodySetForce",
    A_EACH_ARBITER: "cpBodyEachArbiter",
    A_IMPULSE: "cpArbiterTotalImpulse",
    A_COUNT: "cpArbiterGetCount",
    A_DEPTH: "cpArbiterGetDepth",
}

_JIT = os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0")

if _JIT:
    from llvmlite import ir
    from numba import carray, cfunc, types
    from numba.extending import intrinsic

    _PTR, _F64, _I32 = ir.IntType(8).as_pointer(), ir.DoubleType(), ir.IntType(32)
    _VECT = ir.LiteralStructType([_F64, _F64])

    def _function(builder, address, result, arguments):
        kind = ir.FunctionType(result, arguments)
        return builder.inttoptr(address, kind.as_pointer())

    @intrinsic
    def _step(typingctx, function, space, dt):
        """``void f(void *, double)``: cpSpaceStep."""
        sig = types.void(types.intp, types.intp, types.float64)

        def codegen(context, builder, signature, args):
            f = _function(builder, args[0], ir.VoidType(), [_PTR, _F64])
            builder.call(f, [builder.inttoptr(args[1], _PTR), args[2]])
            return context.get_dummy_value()

        return sig, codegen

    @intrinsic
    def _set_vect(typingctx, function, body, x, y):
        """``void f(void *, cpVect)``: cpBodySetForce (the vector in two registers)."""
        sig = types.void(types.intp, types.intp, types.float64, types.float64)

        def codegen(context, builder, signature, args):
            f = _function(builder, args[0], ir.VoidType(), [_PTR, _F64, _F64])
            builder.call(f, [builder.inttoptr(args[1], _PTR), args[2], args[3]])
            return context.get_dummy_value()

        return sig, codegen

    @intrinsic
    def _get_vect(typingctx, function, pointer):
        """``cpVect f(void *)``: cpBodyGetPosition, cpArbiterTotalImpulse, ..."""
        sig = types.UniTuple(types.float64, 2)(types.intp, types.intp)

        def codegen(context, builder, signature, args):
            f = _function(builder, args[0], _VECT, [_PTR])
            r = builder.call(f, [builder.inttoptr(args[1], _PTR)])
            parts = [builder.extract_value(r, 0), builder.extract_value(r, 1)]
            return context.make_tuple(builder, signature.return_type, parts)

        return sig, codegen

    @intrinsic
    def _get_int(typingctx, function, pointer):
        """``int f(void *)``: cpArbiterGetCount."""
        sig = types.int64(types.intp, types.intp)

        def codegen(context, builder, signature, args):
            f = _function(builder, args[0], _I32, [_PTR])
            r = builder.call(f, [builder.inttoptr(args[1], _PTR)])
            return builder.sext(r, ir.IntType(64))

        return sig, codegen

    @intrinsic
    def _get_double_at(typingctx, function, pointer, i):
        """``double f(void *, int)``: cpArbiterGetDepth."""
        sig = types.float64(types.intp, types.intp, types.int64)

        def codegen(context, builder, signature, args):
            f = _function(builder, args[0], _F64, [_PTR, _I32])
            return builder.call(f, [builder.inttoptr(args[1], _PTR), builder.trunc(args[2], _I32)])

        return sig, codegen

    @intrinsic
    def _each(typingctx, function, body, visit, data):
        """``void f(void *, void *, void *)``: cpBodyEachArbiter."""
        sig = types.void(types.intp, types.intp, types.intp, types.intp)

        def codegen(context, builder, signature, args):
            f = _function(builder, args[0], ir.VoidType(), [_PTR, _PTR, _PTR])
            builder.call(f, [builder.inttoptr(a, _PTR) for a in args[1:]])
            return context.get_dummy_value()

        return sig, codegen

    @intrinsic
    def _as_int64s(typingctx, address):
        """The int64 at ``address`` onwards, as a pointer numba's ``carray`` reads."""
        sig = types.CPointer(types.int64)(types.intp)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], ir.IntType(64).as_pointer())

        return sig, codegen

    @intrinsic
    def _as_float64s(typingctx, address):
        sig = types.CPointer(types.float64)(types.intp)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], _F64.as_pointer())

        return sig, codegen

    def _visit(body, arbiter, data):
        """Chipmunk's arbiter callback: one contact's impulse and depth into the scene
        (``data`` is the address vector; the arbiter is seen from the proxy)."""
        addresses = carray(_as_int64s(data), ADDRESS_SIZE)
        scene = carray(_as_float64s(addresses[A_SCENE]), SCENE_SIZE)
        ix, iy = _get_vect(addresses[A_IMPULSE], arbiter)
        dt = scene[C_DT]
        scene[C_CONTACT] += ix / dt
        scene[C_CONTACT + 1] += iy / dt
        for i in range(_get_int(addresses[A_COUNT], arbiter)):
            depth = -_get_double_at(addresses[A_DEPTH], arbiter, i)
            if depth > scene[C_PENETRATION]:
                scene[C_PENETRATION] = depth

    _CALLBACK: list = []

    def _visit_address() -> int:
        """The address of :func:`_visit` compiled as a C callback (once per process)."""
        if not _CALLBACK:
            with _cache_location():
                signature = types.void(types.intp, types.intp, types.intp)
                _CALLBACK.append(cfunc(signature, cache=True)(_visit))
        return _CALLBACK[0].address

    @kernel
    def scene_react(scene, addresses, xs_x, xs_y, xd_x, xd_y):
        """The scene's half of a tick: the coupling's force from the slave's state at
        the tick's start on the proxy (held, as the slave's F_E was), one step of the
        space, the proxy's contacts read (the module docstring of ``pymunk_scene``)."""
        body = addresses[A_BODY]
        px, py = _get_vect(addresses[A_GET_POSITION], body)
        vx, vy = _get_vect(addresses[A_GET_VELOCITY], body)
        k, b = scene[C_STIFFNESS], scene[C_DAMPING]
        fx = -k * (xs_x - px) - b * (xd_x - vx)
        fy = -k * (xs_y - py) - b * (xd_y - vy)
        scene[C_FORCE], scene[C_FORCE + 1] = fx, fy
        _set_vect(addresses[A_SET_FORCE], body, -fx, -fy)
        _step(addresses[A_STEP], addresses[A_SPACE], scene[C_DT])
        scene[C_CONTACT], scene[C_CONTACT + 1], scene[C_PENETRATION] = 0.0, 0.0, 0.0
        data = np.intp(addresses.ctypes.data)
        _each(addresses[A_EACH_ARBITER], body, addresses[A_VISIT], data)
        scene[C_MAX_PENETRATION] = max(scene[C_MAX_PENETRATION], scene[C_PENETRATION])

    @kernel
    def scene_force_law(scene, addresses, force_law):
        """``[k_v, b_v, k_v p + b_v p']`` from the proxy now (``PymunkScene.force_law``)."""
        body = addresses[A_BODY]
        px, py = _get_vect(addresses[A_GET_POSITION], body)
        vx, vy = _get_vect(addresses[A_GET_VELOCITY], body)
        k, b = scene[C_STIFFNESS], scene[C_DAMPING]
        force_law[0], force_law[1] = k, b
        force_law[2] = k * px + b * vx
        force_law[3] = k * py + b * vy


def _scene_loop(
    params,
    cstate,
    arm_master,
    arm_slave,
    y,
    ticks,
    dt,
    substeps,
    hand,
    force_law,
    force_scaling,
    singularity_margin,
    max_joint_speed,
    passivity,
    count,
    log,
    meas,
    out,
    scene,
    addresses,
    history,
):
    """``count`` ticks in a pymunk scene: per tick the force law from the proxy, one
    tick of the controller's loop, the slave's state into ``history[k]`` and the
    scene's half (:func:`scene_react`); (ticks done, status).  Tick k runs at
    ``(ticks + k) dt``, as the Python tick's clock does."""
    one = np.int64(1)  # one tick a call, typed int64: a literal 1 would make numba
    # compile the controller's whole loop again for Literal[int](1) (~20-35 s cold)
    for k in range(count):
        scene_force_law(scene, addresses, force_law)
        done, status = loop(  # noqa: F821 (bound by make_scene_loop)
            params,
            cstate,
            arm_master,
            arm_slave,
            y,
            (ticks + k) * dt,
            dt,
            substeps,
            hand,
            force_law,
            force_scaling,
            singularity_margin,
            max_joint_speed,
            passivity,
            one,
            log[k : k + 1],
            meas,
            out,
        )
        if done == 0:
            return k, status
        row = log[k]
        history[k, 0], history[k, 1] = row[L_XS], row[L_XS + 1]
        history[k, 2], history[k, 3] = row[L_XS_DOT], row[L_XS_DOT + 1]
        scene_react(scene, addresses, row[L_XS], row[L_XS + 1], row[L_XS_DOT], row[L_XS_DOT + 1])
    return count, STATUS_OK


def make_scene_loop(loop, name: str):
    """:func:`_scene_loop` compiled with a controller's ``loop`` bound (as
    :func:`teleop_gym.model.loop.make_batch_loop` binds it)."""
    return kernel(bind(_scene_loop, name, loop=loop))


def scene_loop(loop):
    """The scene loop of a controller's compiled loop (made once per process)."""
    return derived_loop(loop, "_scene", make_scene_loop)


_BRIDGE: list = []  # [addresses of Chipmunk's functions] or [None], decided once


def _function_addresses() -> np.ndarray:
    from pymunk._chipmunk import ffi, lib

    addresses = np.zeros(ADDRESS_SIZE, dtype=np.int64)
    for slot, name in _FUNCTIONS.items():
        addresses[slot] = int(ffi.cast("uintptr_t", ffi.addressof(lib, name)))
    addresses[A_VISIT] = _visit_address()
    return addresses


def address_of(cdata) -> int:
    from pymunk._chipmunk import ffi

    return int(ffi.cast("uintptr_t", cdata))


def _round_trip(functions: np.ndarray) -> bool:
    """A proxy pressed into a wall, stepped from compiled code and through pymunk's
    Python API: True if both give the same proxy, force and contacts bit for bit."""
    import pymunk

    def space():
        s = pymunk.Space()
        s.iterations = 30
        body = pymunk.Body(0.05, pymunk.moment_for_circle(0.05, 0, 0.02))
        body.position, body.velocity = (0.1, 0.035), (0.3, -0.2)
        s.add(body, pymunk.Circle(body, 0.02))
        s.add(pymunk.Segment(s.static_body, (-1.0, 0.0), (1.0, 0.0), 0.01))
        return s, body

    scene = np.zeros(SCENE_SIZE)
    scene[C_STIFFNESS], scene[C_DAMPING], scene[C_DT] = 500.0, 10.0, 1e-3
    compiled_space, compiled_body = space()
    addresses = functions.copy()
    addresses[A_SPACE] = address_of(compiled_space._space)
    addresses[A_BODY] = address_of(compiled_body._body)
    addresses[A_SCENE] = scene.ctypes.data
    python_space, python_body = space()
    from pymunk._chipmunk import lib

    touched = False
    for k in range(200):
        xs = (0.1 + 1e-4 * k, 0.02 - 1e-4 * k)
        xd = (0.1, -0.1)
        scene_react(scene, addresses, xs[0], xs[1], xd[0], xd[1])
        p, v = python_body.position, python_body.velocity
        fx = -500.0 * (xs[0] - p.x) - 10.0 * (xd[0] - v.x)
        fy = -500.0 * (xs[1] - p.y) - 10.0 * (xd[1] - v.y)
        python_body.force = (-fx, -fy)
        python_space.step(1e-3)
        total, deepest = [0.0, 0.0], 0.0

        def visit(arbiter, total=total):
            nonlocal deepest
            impulse = arbiter.total_impulse
            total[0] += impulse.x / 1e-3
            total[1] += impulse.y / 1e-3
            for i in range(lib.cpArbiterGetCount(arbiter._arbiter)):
                deepest = max(deepest, -lib.cpArbiterGetDepth(arbiter._arbiter, i))

        python_body.each_arbiter(visit)
        touched = touched or total[1] != 0.0
        same = (
            tuple(compiled_body.position) == tuple(python_body.position)
            and tuple(compiled_body.velocity) == tuple(python_body.velocity)
            and (scene[C_FORCE], scene[C_FORCE + 1]) == (fx, fy)
            and (scene[C_CONTACT], scene[C_CONTACT + 1]) == tuple(total)
            and scene[C_PENETRATION] == deepest
        )
        if not same:
            return False
    return touched


def bridge() -> np.ndarray | None:
    """The addresses of Chipmunk's functions for the compiled scene loop, or None where
    it is not used (numba's JIT off, Windows' calling convention, a failed round trip;
    ``TELEOP_GYM_PYTHON_SCENES=1`` asks for the Python tick)."""
    if not _BRIDGE:
        usable = (
            _JIT
            and sys.platform != "win32"
            and os.environ.get("TELEOP_GYM_PYTHON_SCENES", "0") in ("", "0")
        )
        functions, why = None, ""
        if usable:
            try:  # pymunk's cffi library and its private handles (_space, _body, ...)
                functions = _function_addresses()
                if not _round_trip(functions):
                    functions, why = None, "disagree with pymunk's API on this platform"
            except (ImportError, AttributeError) as error:  # another pymunk's internals
                functions, why = None, f"are not reachable in this pymunk ({error})"
        if why:
            import warnings

            warnings.warn(
                f"pymunk scenes: the compiled Chipmunk calls {why}; the scenes tick "
                "from Python (slower, the same model)",
                RuntimeWarning,
                stacklevel=2,
            )
        _BRIDGE.append(functions)
    return _BRIDGE[0]
