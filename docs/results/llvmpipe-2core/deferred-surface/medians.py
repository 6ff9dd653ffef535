#!/usr/bin/env python3
# Medians over frames and runs of the main passes: medians.py FOLDER BUILD... (runs under FOLDER/BUILD.N/bench.csv)
import csv,sys,statistics,collections,glob
# cmp.py DIR variants : median over frames & rounds of main passes
tag=sys.argv[1]; vs=sys.argv[2:]
keep=['frame','shading','forward','gbuffer','lighting','shading bins','worklist build','culling','visibility','light lists','depth pyramid','depth','bin scatter']
tab=collections.defaultdict(dict)
for v in vs:
    d=collections.defaultdict(list)
    for f in glob.glob(f'{tag}/{v}.*/bench.csv'):
        for r in csv.DictReader(open(f)):
            d[(r['scene'],r['samples'],r['pipeline'],r['pass'])].append(float(r['ms']))
    for k,x in d.items():
        if k[3] in keep: tab[k][v]=statistics.median(x)
print('%-40s'%'', ' '.join('%9s'%v for v in vs))
for k in sorted(tab):
    print('%-40s'%(' '.join(k[:3])+' '+k[3]), ' '.join('%9.1f'%tab[k].get(v,float('nan')) for v in vs))
