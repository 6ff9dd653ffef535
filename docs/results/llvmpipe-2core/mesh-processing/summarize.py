#!/usr/bin/env python3
"""Medians of the interleaved --mesh-processing on/off bench runs in this folder
(<file>-<on|off>-r<round>.json, one `visbuf bench` each) as a Markdown table."""
import json, glob, re, statistics as st, sys, os
root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
PASSES = {'visibility': ['visibility', 'shading'], 'visibility:paper': ['visibility', 'shading'], 'visibility:pixel': ['visibility', 'shading'],
          'gbuffer': ['gbuffer', 'lighting'], 'forward': ['depth', 'forward']}
data = {}
for path in sorted(glob.glob(f'{root}/*-r*.json')):
    m = re.match(r'(.*)-(on|off)-r(\d+)\.json$', os.path.basename(path))
    name, mode, rnd = m.group(1), m.group(2), int(m.group(3))
    j = json.load(open(path))
    s = j['scenes'][0]
    for p in s['runs'][0]['pipelines']:
        for ps in p['passes']:
            if ps['name'] in PASSES[p['pipeline']] + ['frame']:
                data.setdefault((name, p['pipeline'], ps['name']), {}).setdefault(mode, {})[rnd] = ps['median_ms']
    data.setdefault((name, 'stats'), {})[mode] = s['stats']
    dev = j['device']
print(f"device: {dev['name']}, driver {dev['driver']}")
for key in sorted(k for k in data if k[1] == 'stats'):
    print(key[0], 'off', data[key]['off']['unique_vertices'], 'on', data[key]['on']['unique_vertices'])
print('| file | pipeline | pass | off ms (median) | on ms (median) | on/off | per-round on/off |')
print('|---|---|---|---|---|---|---|')
for key in sorted(k for k in data if k[1] != 'stats'):
    d = data[key]
    rounds = sorted(set(d['off']) & set(d['on']))
    off = st.median(d['off'][r] for r in rounds); on = st.median(d['on'][r] for r in rounds)
    per = [d['on'][r] / d['off'][r] for r in rounds]
    print(f"| {key[0]} | {key[1]} | {key[2]} | {off:.1f} | {on:.1f} | {on/off:.3f} | {' '.join(f'{x:.2f}' for x in per)} (median {st.median(per):.3f}) |")
