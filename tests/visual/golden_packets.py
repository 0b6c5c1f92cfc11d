#!/usr/bin/env python3
"""Expected bytes of the visual golden-packet tests (test_visual_codec.cpp).

Written from the documented layouts only (FlightGear src/Network/net_fdm.hxx
and src/MultiPlayer/mpmessages.hxx; "Exchanging Data with X-Plane";
docs/hsim-visual.md) with Python's struct module, independently of the C++
encoders. Run once; its output is pasted into the test. Derived quantities
(body velocity, Euler rates, ECEF, angle-axis) follow the formulas stated in
hal/include/hal/visual/visual_codec.hpp, in the same order of operations, so that
the doubles round to the same float32.
"""
import math
import struct

# ---- the golden frame (same literals as GoldenFrame() in the test) ----
F = dict(seq=42, tick=1234, sim_time_s=12.5, utc_s=1782028812.5,  # 2026-06-21T08:00:12.5Z
         inceptor_seq=777, inceptor_first_tick=1230,
         t=(1_000_000_000, 1_000_200_000, 150_000, 1_000_400_000, 1_000_450_000, 1_000_500_000))
H = dict(lat=0.8726646259971648, lon=-0.08726646259971647, alt=30.5, pos=(100.25, -50.5, -30.5),
         q=(0.7071067811865476, 0.0, 0.0, 0.7071067811865476), roll=0.01, pitch=-0.02, yaw=1.5707963267948966,
         vel=(10.0, 2.0, -1.5), omega=(0.1, -0.05, 0.02), sf=(0.5, -0.25, -9.80665),
         az=1.25, rotor_omega=21.98, tail_az=3.0, blades=5, flap=(0.01, 0.02, 0.03, 0.04, 0.05, 0.0, 0.0, 0.0),
         coll=0.55, lon_cyc=0.1, lat_cyc=-0.2, ped=0.05, wow=False)
S = dict(lat=0.8725, lon=-0.0871, alt=0.0, pos=(300.0, 200.0, 0.0),
         q=(0.9238795325112867, 0.0, 0.0, 0.3826834323650898), roll=0.03, pitch=0.01, yaw=0.7853981633974483,
         vel=(4.242640687119285, 4.242640687119285, 0.1), omega=(0.01, 0.005, 0.0),
         spot=(305.0, 205.0, -8.0), spot_vel=(4.2, 4.3, 0.2))
U = dict(airspeed=10.5, radar=22.5, vs=1.5, torque=0.62, deck_roll=0.03, deck_pitch=0.01,
         remaining=4.5, dist=206.0, bearing=1.0, cue=3)


def qmul(a, b):
    return (a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0])


def qrot(q, v):
    r = qmul(qmul(q, (0.0, v[0], v[1], v[2])), (q[0], -q[1], -q[2], -q[3]))
    return r[1:]


def qrot_inv(q, v):
    return qrot((q[0], -q[1], -q[2], -q[3]), v)


def hexdump(b):
    return b.hex()


# ---- FGNetFDM v24, big endian ----
def fgnetfdm():
    h = H
    vb = qrot_inv(h['q'], h['vel'])
    speed = math.sqrt(vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2])
    alpha = math.atan2(vb[2], vb[0]) if speed > 1 else 0.0
    beta = math.asin(vb[1] / speed) if speed > 1 else 0.0
    p, q, r = h['omega']
    sphi, cphi, cth = math.sin(h['roll']), math.cos(h['roll']), math.cos(h['pitch'])
    phidot = p + (q * sphi + r * cphi) * math.tan(h['pitch'])
    thetadot = q * cphi - r * sphi
    psidot = (q * sphi + r * cphi) / cth
    ft = 1.0 / 0.3048
    kt = 3600.0 / 1852.0
    rpm = h['rotor_omega'] * 60.0 / (2.0 * math.pi)
    b = struct.pack('>II', 24, 0)
    b += struct.pack('>ddd', h['lon'], h['lat'], h['alt'])
    b += struct.pack('>6f', U['radar'], h['roll'], h['pitch'], h['yaw'], alpha, beta)
    b += struct.pack('>11f', phidot, thetadot, psidot, U['airspeed'] * kt, -h['vel'][2] * ft,
                     h['vel'][0] * ft, h['vel'][1] * ft, h['vel'][2] * ft, vb[0] * ft, vb[1] * ft, vb[2] * ft)
    b += struct.pack('>3f', *(c * ft for c in h['sf']))
    b += struct.pack('>2f', 0.0, 0.0)
    b += struct.pack('>I4I', 1, 2, 0, 0, 0)
    # fuel_flow, fuel_px, egt, cht, mp_osi [4 each]; tit[0] = the frame tag (seq); oil_temp, oil_px
    b += struct.pack('>4f', rpm, 0, 0, 0) + struct.pack('>20f', *([0.0] * 20))
    b += struct.pack('>4f', F['seq'] % (1 << 24), 0, 0, 0) + struct.pack('>8f', *([0.0] * 8))
    b += struct.pack('>I4f', 0, 0, 0, 0, 0)
    b += struct.pack('>I3I', 3, 0, 0, 0) + struct.pack('>3f', 1, 1, 1) + struct.pack('>6f', *([0.0] * 6))
    b += struct.pack('>Iif', int(F['utc_s']), 0, 0.0)  # cur_time: UTC, whole seconds
    b += struct.pack('>10f', h['lon_cyc'], 0, 0, 0, h['lat_cyc'], -h['lat_cyc'], h['ped'], 0, 0, 0)
    assert len(b) == 408, len(b)
    return b


# ---- FlightGear multiplayer position message, XDR big endian ----
A = 6378137.0
FL = 1.0 / 298.257223563
E2 = FL * (2.0 - FL)


def ecef(lat, lon, alt):
    s, c = math.sin(lat), math.cos(lat)
    rn = A / math.sqrt(1.0 - E2 * s * s)
    return ((rn + alt) * c * math.cos(lon), (rn + alt) * c * math.sin(lon), (rn * (1.0 - E2) + alt) * s)


def q_ecef_ned(lat, lon):
    hz = 0.5 * lon
    hy = 0.5 * (-0.5 * math.pi - lat)
    return qmul((math.cos(hz), 0.0, 0.0, math.sin(hz)), (math.cos(hy), 0.0, math.sin(hy), 0.0))


def angle_axis(q):
    if q[0] < 0:
        q = tuple(-c for c in q)
    v = math.sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    ang = 2.0 * math.atan2(v, q[0])
    return (q[1] / v * ang, q[2] / v * ang, q[3] / v * ang)


def fg_mp_ship():
    s = S
    b = struct.pack('>6I', 0x46474653, 0x00010001, 7, 232, 0, 0) + b'FREMM'.ljust(8, b'\0')
    b += b'Models/Ships/frigate.xml'.ljust(96, b'\0')
    b += struct.pack('>dd', F['sim_time_s'], 0.0)
    b += struct.pack('>3d', *ecef(s['lat'], s['lon'], s['alt']))
    b += struct.pack('>3f', *angle_axis(qmul(q_ecef_ned(s['lat'], s['lon']), s['q'])))
    b += struct.pack('>3f', *qrot_inv(s['q'], s['vel']))
    b += struct.pack('>3f', *qrot_inv(s['q'], s['omega']))
    b += struct.pack('>6f', *([0.0] * 6)) + struct.pack('>I', 0)
    assert len(b) == 232, len(b)
    return b


# ---- X-Plane, little endian ----
def vehx():
    d = 180.0 / math.pi
    hd = H['yaw'] * d
    if hd < 0:
        hd += 360.0
    b = b'VEHX\0' + struct.pack('<i3d3f', 0, H['lat'] * d, H['lon'] * d, H['alt'], hd, H['pitch'] * d, H['roll'] * d)
    assert len(b) == 45
    return b


def dref():
    path = b'sim/operation/override/override_planepath[0]'
    b = b'DREF\0' + struct.pack('<f', 1.0) + path + b'\0' + b' ' * (500 - len(path) - 1)
    assert len(b) == 509
    return b


# ---- hsim-visual v2, little endian (docs/hsim-visual.md) ----
def hsim_visual():
    h, s = H, S
    b = b'HSVF' + struct.pack('<HH', 2, 688)
    b += struct.pack('<QQdQQ', F['seq'], F['tick'], F['sim_time_s'], F['inceptor_seq'], F['inceptor_first_tick'])
    b += struct.pack('<6q', *F['t'])
    b += struct.pack('<II', 1 if h['wow'] else 0, h['blades'])
    b += struct.pack('<3d', h['lat'], h['lon'], h['alt']) + struct.pack('<3d', *h['pos']) + struct.pack('<4d', *h['q'])
    b += struct.pack('<3d', h['roll'], h['pitch'], h['yaw']) + struct.pack('<3d', *h['vel'])
    b += struct.pack('<3d', *h['omega']) + struct.pack('<3d', *h['sf'])
    b += struct.pack('<3d', h['az'], h['rotor_omega'], h['tail_az']) + struct.pack('<8d', *h['flap'])
    b += struct.pack('<4d', h['coll'], h['lon_cyc'], h['lat_cyc'], h['ped'])
    b += struct.pack('<3d', s['lat'], s['lon'], s['alt']) + struct.pack('<3d', *s['pos']) + struct.pack('<4d', *s['q'])
    b += struct.pack('<3d', s['roll'], s['pitch'], s['yaw']) + struct.pack('<3d', *s['vel'])
    b += struct.pack('<3d', *s['omega']) + struct.pack('<3d', *s['spot']) + struct.pack('<3d', *s['spot_vel'])
    b += struct.pack('<9d', U['airspeed'], U['radar'], U['vs'], U['torque'], U['deck_roll'], U['deck_pitch'],
                     U['remaining'], U['dist'], U['bearing'])
    b += struct.pack('<II', U['cue'], 0)
    b += struct.pack('<d', F['utc_s'])
    assert len(b) == 688, len(b)
    return b


if __name__ == '__main__':
    for name, fn in [('kFgNetFdmHex', fgnetfdm), ('kFgMpShipHex', fg_mp_ship), ('kVehxHex', vehx),
                     ('kDrefHex', dref), ('kHsimVisualHex', hsim_visual)]:
        h = hexdump(fn())
        print('constexpr const char* %s =' % name)
        for i in range(0, len(h), 96):
            print('    "%s"' % h[i:i + 96])
        print('    ;')
