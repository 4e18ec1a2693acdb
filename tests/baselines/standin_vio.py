#!/usr/bin/env python3
"""Stand-in for the external VIO systems in tests (no real system is installed here).

It is started exactly as the real system would be, with the adapter's default command line, and
behaves like it at the file level: it reads the exported native input (image lists, times files,
the exported configuration where that names the output) and writes a trajectory in the system's
documented output format, frame and units. The poses are the sequence's ground truth (from
$VTI_STANDIN_GT, an ASL state_groundtruth_estimate0/data.csv) moved into a different world frame
(yaw 40 deg, offset (5, -2, 1)), so the import and an SE(3)-aligned evaluation can be checked
exactly.

$VTI_STANDIN_SYSTEM: okvis2 | openvins | orbslam3 | vins-fusion | dmvio | rovtio
$VTI_STANDIN_MODE:   ok | crash (SIGABRT after half) | fail (exit 3) | hang (sleep after half) |
                     empty | truncate (half, then a cut line) | lost (1.5 s hole)
"""
import math
import os
import sys
import time


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def qrot(q, v):
    w, x, y, z = qmul(qmul(q, (0.0,) + tuple(v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


YAW = math.radians(40.0)
Q_XW = (math.cos(YAW / 2), 0.0, 0.0, math.sin(YAW / 2))
T_XW = (5.0, -2.0, 1.0)


def to_system_world(p, q):
    pr = qrot(Q_XW, p)
    return (pr[0] + T_XW[0], pr[1] + T_XW[1], pr[2] + T_XW[2]), qmul(Q_XW, q)


def read_gt(path):
    gt = {}
    with open(path) as f:
        for line in f:
            if not line.strip() or line.startswith('#'):
                continue
            v = line.strip().split(',')
            gt[int(v[0])] = ((float(v[1]), float(v[2]), float(v[3])),
                             (float(v[4]), float(v[5]), float(v[6]), float(v[7])))
    return gt


def stamps_from_asl(mav0):
    out = []
    with open(os.path.join(mav0, 'cam0', 'data.csv')) as f:
        for line in f:
            if line.strip() and not line.startswith('#'):
                t, name = line.strip().split(',')
                if not os.path.exists(os.path.join(mav0, 'cam0', 'data', name)):
                    sys.exit('missing image ' + name)
                out.append(int(t))
    return out


def config_value(path, key):
    with open(path) as f:
        for line in f:
            if line.strip().startswith(key + ':'):
                return line.split(':', 1)[1].split('#')[0].strip().strip('"')
    sys.exit('no %s in %s' % (key, path))


def main():
    system = os.environ['VTI_STANDIN_SYSTEM']
    mode = os.environ.get('VTI_STANDIN_MODE', 'ok')
    gt = read_gt(os.environ['VTI_STANDIN_GT'])
    a = sys.argv[1:]
    if system == 'okvis2':            # config mav0
        stamps = stamps_from_asl(a[1])
        out, kind = os.path.join(a[1], 'okvis2-vio_trajectory.csv'), 'okvis'
    elif system == 'openvins':        # config mav0 output
        stamps = stamps_from_asl(a[1])
        out, kind = config_value(a[0], 'filepath_est'), 'ov'
    elif system == 'orbslam3':        # vocabulary settings sequence times name
        stamps = [int(l) for l in open(a[3]) if l.strip()]
        for t in stamps:
            if not os.path.exists(os.path.join(a[2], 'mav0', 'cam1', 'data', '%d.png' % t)):
                sys.exit('missing right image %d' % t)
        out, kind = a[4] + '_frames.txt', 'orb'
    elif system == 'vins-fusion':     # config mav0
        stamps = stamps_from_asl(a[1])
        out, kind = os.path.join(config_value(a[0], 'output_path'), 'vio.csv'), 'vins'
    elif system == 'dmvio':           # key=value arguments
        kv = dict(x.split('=', 1) for x in a)
        images = kv['files']
        stamps = [int(l.split()[0]) for l in open(os.path.join(os.path.dirname(images), 'times.txt')) if l.strip()]
        out, kind = kv['resultsPrefix'] + 'resultScaled.txt', 'tum'
    elif system == 'rovtio':          # info mav0 output
        stamps = stamps_from_asl(a[1])
        out, kind = a[2], 'tum'
    else:
        sys.exit('unknown system ' + system)

    if mode == 'empty':
        open(out, 'w').close()
        return 0
    rows = [t for t in stamps if t in gt]
    if mode in ('crash', 'fail', 'hang', 'truncate'):
        rows = rows[:len(rows) // 2]
    if mode == 'lost':
        t0 = rows[len(rows) // 3]
        rows = [t for t in rows if not (t0 < t <= t0 + 1_500_000_000)]
    with open(out, 'w') as f:
        if kind == 'okvis':
            f.write('timestamp, p_WS_W_x, p_WS_W_y, p_WS_W_z, q_WS_x, q_WS_y, q_WS_z, q_WS_w, v_WS_W_x, '
                    'v_WS_W_y, v_WS_W_z, b_g_x, b_g_y, b_g_z, b_a_x, b_a_y, b_a_z\n')
        for t in rows:
            p, q = to_system_world(*gt[t])
            w, x, y, z = q
            if kind == 'okvis':
                f.write('%d, %.9f, %.9f, %.9f, %.9f, %.9f, %.9f, %.9f, 0, 0, 0, 0, 0, 0, 0, 0, 0\n' % (t, *p, x, y, z, w))
            elif kind == 'ov':   # JPL q_GtoI has the components of Hamilton q_ItoG
                f.write('%.5f %.6f %.6f %.6f %.6f %.6f %.6f %.6f 0 0 0 0 0 0 0 0 0\n' % (t * 1e-9, x, y, z, w, *p))
            elif kind == 'orb':  # 1e9 * (t in double seconds), fixed 6 decimals, Twb
                f.write('%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n' % (1e9 * (t / 1e9), *p, x, y, z, w))
            elif kind == 'vins':
                f.write('%.0f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,0,0,0,\n' % (t, *p, w, x, y, z))
            else:
                f.write('%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n' % (t * 1e-9, *p, x, y, z, w))
        if mode == 'truncate':
            f.write('%d,1.0' % (rows[-1] + 1) if kind in ('vins', 'okvis') else '%.5f 1.0' % (rows[-1] * 1e-9 + 0.04))
        f.flush()
    if mode == 'crash':
        os.abort()
    if mode == 'fail':
        return 3
    if mode == 'hang':
        time.sleep(60)
    return 0


if __name__ == '__main__':
    sys.exit(main())
