#!/usr/bin/env python3
"""Writes the small crafted ULog seeds for fuzz/ulog_fuzzer.cc (run from this folder)."""
import struct


def msg(t, payload):
    return struct.pack('<HB', len(payload), ord(t)) + payload


def kv(key, value, prefix=None):
    k = key.encode()
    head = b'' if prefix is None else bytes([prefix])
    return head + bytes([len(k)]) + k + value


def header(version=1, ts=1000):
    return b'ULog\x01\x12\x35' + bytes([version]) + struct.pack('<Q', ts)


def flags(compat=0, incompat=0, offsets=(0, 0, 0)):
    return msg('B', bytes([compat]) + bytes(7) + bytes([incompat]) + bytes(7) + struct.pack('<3Q', *offsets))


SYNC = bytes([0x2f, 0x73, 0x13, 0x20, 0x25, 0x0c, 0xbb, 0x12])


def px4_topics():
    b = header()
    b += flags(compat=1)
    b += msg('F', b'esc_report:uint32_t timestamp;int32_t esc_rpm;uint8_t[4] _padding0;')
    b += msg('F', b'esc_status:uint64_t timestamp;uint8_t esc_count;uint8_t[7] _padding0;esc_report[4] esc;')
    b += msg('F', b'vehicle_attitude:uint64_t timestamp;float[4] q;')
    b += msg('F', b'sensor_combined:uint64_t timestamp;float[3] gyro_rad;float[3] accelerometer_m_s2;')
    b += msg('F', b'vehicle_local_position:uint64_t timestamp;float x;float y;float z;float vx;float vy;float vz;'
                  b'bool xy_valid;bool z_valid;bool v_xy_valid;bool v_z_valid;')
    b += msg('F', b'actuator_motors:uint64_t timestamp;float[4] control;')
    b += msg('F', b'actuator_armed:uint64_t timestamp;bool armed;uint8_t[7] _padding0;')
    b += msg('F', b'battery_status:uint64_t timestamp;float voltage_v;')
    b += msg('I', kv('char[3] sys_name', b'PX4'))
    b += msg('M', kv('char[2] perf', b'ab', 0)) + msg('M', kv('char[2] perf', b'cd', 1))
    b += msg('P', kv('int32_t CA_ROTOR_COUNT', struct.pack('<i', 4)))
    b += msg('Q', kv('float MPC_THR_HOVER', struct.pack('<f', 0.5), 1))
    names = ['esc_status', 'vehicle_attitude', 'sensor_combined', 'vehicle_local_position', 'actuator_motors',
             'actuator_armed', 'battery_status']
    for i, n in enumerate(names):
        b += msg('A', struct.pack('<BH', 0, i) + n.encode())
    for k in range(6):
        t = 2000 + 4000 * k
        b += msg('D', struct.pack('<HQ4f', 1, t, 1, 0, 0, 0))
        b += msg('D', struct.pack('<HQ6f', 2, t + 1, 0, 0, 0, 0, 0, -9.8))
        b += msg('D', struct.pack('<HQ6f4?', 3, t + 2, 0, 0, -0.1 * k, 0, 0, -0.1, True, True, True, True))
        b += msg('D', struct.pack('<HQ4f', 4, t + 3, 0.4, 0.4, 0.4, 0.4))
        b += msg('D', struct.pack('<HQB7x', 0, t + 4, 4) + b''.join(struct.pack('<Ii4x', t, 5000) for _ in range(4)))
        if k % 2 == 0:
            b += msg('D', struct.pack('<HQ?', 5, t + 5, k > 0))
            b += msg('D', struct.pack('<HQf', 6, t + 6, 16.2))
    b += msg('L', b'6' + struct.pack('<Q', 5000) + b'[commander] Takeoff detected')
    b += msg('C', b'4' + struct.pack('<HQ', 1, 6000) + b'tagged')
    b += msg('S', SYNC)
    b += msg('O', struct.pack('<H', 30))
    b += msg('P', kv('int32_t CA_ROTOR_COUNT', struct.pack('<i', 4)))
    b += msg('R', struct.pack('<H', 1))
    return b


def appended():
    body = header()
    defs = msg('F', b'x:uint64_t timestamp;int16_t v;') + msg('A', struct.pack('<BH', 0, 7) + b'x')
    data = b''.join(msg('D', struct.pack('<HQh', 7, 100 * k, k)) for k in range(4))
    tail = msg('M', kv('char[4] crash', b'boom', 0)) + msg('D', struct.pack('<HQh', 7, 900, 9))
    start = len(body) + 43 + len(defs) + len(data)
    return body + flags(incompat=1, offsets=(start, 0, 0)) + defs + data + tail


def version0():
    return (header(version=0) + msg('F', b'y:uint64_t timestamp;double d;') + msg('A', struct.pack('<BH', 2, 3) + b'y') +
            msg('D', struct.pack('<HQd', 3, 5, 1.5)) + msg('O', struct.pack('<H', 7)) + msg('D', struct.pack('<HQd', 3, 9, 2.5)))


for name, data in [('px4_topics.ulg', px4_topics()), ('appended.ulg', appended()), ('version0.ulg', version0())]:
    with open(name, 'wb') as f:
        f.write(data)
