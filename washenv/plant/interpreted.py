"""The interpreted step loop: the physics step through pybullet's Python API, for
debugging (``step_loop="python"``).

It makes the same calls with the same doubles in the same order as the compiled loop
(:func:`washenv.plant.stepper.run_steps`), so both give the same trajectory bit for bit
(tests); the plant (:class:`washenv.plant.plant.Plant`) owns the lifecycle and calls one
or the other.
"""

from __future__ import annotations

from typing import Any

import pybullet as pb

from washenv.plant import kernel
from washenv.plant.contact import floor_contact
from washenv.sensors import ImuSample


def advance_interpreted(plant: Any, n: int, new_samples: list[ImuSample],
                        new_reference: list[ImuSample]) -> float | None:
    """``n`` physics steps of ``plant`` (a Plant: typed Any, since plant.py imports this
    module) through pybullet's Python API; the IMU samples completed go to
    ``new_samples`` and ``new_reference``. Returns None, or the squared body speed (NaN:
    a state not finite) that stopped it as unstable, with ``plant.t`` at that step."""
    client = plant.client
    ids = plant.ids
    cab_id, tub_id, joint, floor = ids.cabinet, ids.tub, ids.drum_joint, ids.floor
    dt = plant.dt
    gravity = plant.params.sim.gravity
    torque = plant.params.drum.motor_torque_limit
    sim = plant.params.sim
    max_speed2 = sim.max_body_speed ** 2
    constants, geometry, out, bump = (plant.suspension.constants, plant._geometry, plant._out,
                                      plant._bump)
    acc, gyro, accel, drive = (plant.truth.acc, plant._gyro_buf, plant._accel_buf,
                               plant._drive_buf)
    block, row = len(gyro), plant._buf_i
    suspension_kernel, post_step_kernel = kernel.suspension_kernel, kernel.post_step_kernel
    apply = plant._apply
    get_pose, get_velocity = pb.getBasePositionAndOrientation, pb.getBaseVelocity
    get_joint = pb.getJointState
    get_contacts, motor_control, step = (pb.getContactPoints, pb.setJointMotorControl2,
                                         pb.stepSimulation)
    velocity_control = pb.VELOCITY_CONTROL
    drive_at = plant.damper_drive.at
    rad_s_at = plant.profile.rad_s_at
    lumps, drum, wrench = plant._lumps, plant._drum, plant._wrench
    lump_wrench = kernel.lump_wrench
    cp, cq, cv, cw, tp, tq, tv, tw = plant._raw
    t = plant.t
    for _ in range(n):
        levels, (f_left, f_right) = drive_at(t)
        plant.levels = levels
        suspension_kernel(constants, cp, cq, cv, cw, tp, tq, tv, tw, f_left, f_right, bump,
                          out)
        if lumps is not None:  # stepper.run_steps' order, operation for operation
            lump_wrench(lumps, tq, tv, tw, drum, dt, gravity, wrench)
            plant._apply_lumps(cp, tp, out, wrench)
            drum[kernel.DRUM_PREV_RATE] = drum[kernel.DRUM_RATE]
            drum[kernel.TUB_PREV_VEL:kernel.TUB_PREV_VEL + 3] = tv
            drum[kernel.TUB_PREV_OMEGA:kernel.TUB_PREV_OMEGA + 3] = tw
        else:
            apply(cp, tp, out)
        target = rad_s_at(t + dt)
        if target != plant._motor_target:  # stepper.run_steps: a target is sent once
            motor_control(tub_id, joint, velocity_control, targetVelocity=target,
                          force=torque, physicsClientId=client)
            plant._motor_target = target
        step(physicsClientId=client)
        t += dt
        cp, cq = get_pose(cab_id, physicsClientId=client)
        cv, cw = get_velocity(cab_id, physicsClientId=client)
        tp, tq = get_pose(tub_id, physicsClientId=client)
        tv, tw = get_velocity(tub_id, physicsClientId=client)
        angle, rate, _, motor_torque = get_joint(tub_id, joint, physicsClientId=client)
        drive[row, 0], drive[row, 1] = motor_torque, angle
        if lumps is not None:
            drum[kernel.DRUM_ANGLE], drum[kernel.DRUM_RATE] = angle, rate
        contact = floor_contact(get_contacts(cab_id, floor, physicsClientId=client), cp, cq)
        speed2 = post_step_kernel(geometry, cp, cq, cv, cw, tv, contact, out, acc, gyro,
                                  accel, row, dt, gravity)
        if not speed2 < max_speed2:  # also catches NaN
            plant.t = t
            return float(speed2)
        row += 1
        if row == block:
            plant._read_imu(gyro, accel, new_samples, new_reference)
            row = 0
    plant.t = t
    plant.step_count += n
    # Nothing moves between a step's end and the next step's start: the bodies read
    # after this step are the next call's starting state.
    plant._raw = (cp, cq, cv, cw, tp, tq, tv, tw)
    plant._buf_i = row
    return None
