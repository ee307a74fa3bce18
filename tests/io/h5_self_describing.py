# Checks that HDF5 run files describe themselves (issue 16), with h5py and no
# suffsim code: walks every object of every file given and prints what is
# wrong; exit 0 only when nothing is.
#   - every attribute value is a str (arrays of str included), never bytes;
#     the one number is the frames' `time` attribute (float64, s);
#   - every dataset has a `units` attribute, never empty or "unknown";
#     frames: position, radius m, velocity m/s, fraction, contacts 1;
#   - every series (/series/...) has `columns` and `units` with one entry per
#     column: an n x 2 series ["time", <name>] and ["s", <unit>], a 1-D one
#     [<name>] and [<unit>].
# With --all-kinds the files together must show every kind of dataset
# (frames with velocities, 1-D and n x 2 series, an SFT step's series,
# section images), so that a run that stopped writing one is noticed.
import sys

import h5py
import numpy as np

FRAME_UNITS = {'position': 'm', 'radius': 'm', 'velocity': 'm/s', 'fraction': '1', 'contacts': '1'}


def values(v):
    return list(v) if isinstance(v, np.ndarray) else [v]


def check(path, bad, seen):
    f = h5py.File(path, 'r')

    def check_attrs(name, obj):
        for k, v in obj.attrs.items():
            if name.startswith('frames/') and isinstance(obj, h5py.Group) and k == 'time':
                if not isinstance(v, (float, np.floating)):
                    bad.append(f'{path}:/{name}@time is {type(v).__name__}, not a number')
                continue
            for x in values(v):
                if not isinstance(x, str):
                    bad.append(f'{path}:/{name}@{k} is {type(x).__name__} ({x!r:.40}), not str')

    def visit(name, obj):
        check_attrs(name, obj)
        if not isinstance(obj, h5py.Dataset):
            return
        if 'units' not in obj.attrs:
            bad.append(f'{path}:/{name} has no units')
            return
        units = values(obj.attrs['units'])
        if any(u in ('', 'unknown') for u in units):
            bad.append(f'{path}:/{name} units {units}')
        last = name.split('/')[-1]
        if name.startswith('series/'):
            ncols = obj.shape[1] if obj.ndim == 2 else 1
            cols = values(obj.attrs['columns']) if 'columns' in obj.attrs else []
            want = ['time', last] if obj.ndim == 2 else [last]
            if cols != want or len(units) != ncols or (ncols == 2 and units[0] != 's'):
                bad.append(f'{path}:/{name} ({ncols} column(s)): columns {cols}, units {units}; '
                           f'expected columns {want} and one unit per column (time in s)')
            seen['n x 2 series' if obj.ndim == 2 else '1-D series'] += 1
            seen['SFT step series'] += last.startswith('step')
        elif name.startswith('sections/'):
            seen['sections'] += 1
        elif name.startswith('frames/'):
            seen['frame datasets'] += 1
            seen['velocities'] += last == 'velocity'
            if units != [FRAME_UNITS.get(last)]:
                bad.append(f'{path}:/{name} units {units}, expected {FRAME_UNITS.get(last)}')

    check_attrs('', f)
    for k in ('run_id', 'study', 'parameters', 'suffsim_version', 'suffsim_git_commit'):
        if k not in f.attrs:
            bad.append(f'{path}: root attribute {k} missing')
    f.visititems(visit)
    f.close()


def main(argv):
    all_kinds = '--all-kinds' in argv
    paths = [a for a in argv if a != '--all-kinds']
    bad = []
    seen = dict.fromkeys(['frame datasets', 'velocities', '1-D series', 'n x 2 series',
                          'SFT step series', 'sections'], 0)
    for path in paths:
        check(path, bad, seen)
    if all_kinds:
        bad += [f'no {k} dataset was looked at' for k, n in seen.items() if n == 0]
    for b in bad:
        print(b)
    print(f'{len(paths)} file(s) checked: {seen}')
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
