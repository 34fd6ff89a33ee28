#!/usr/bin/env python3
"""The large grains' share of the bed-normal stress along a laterally uniform DEM run (docs/calibration.md §11).

usage: stress_partition.py RUN_DIR WINDOWS      (WINDOWS e.g. 1:5,5:12,12:25,25:61,61:100)

Mixture theory drives segregation by the stress the large grains carry beyond their volume share
(Gray & Thornton 2005; Hill & Tan 2014: partial stresses). From the layer history (data.h5 /layers,
per-species partial stresses: contact moments plus kinetic flux, dem/layer_statistics.hpp), per
window and bin of the layer's start c, core rows 3-15: f_zz = szz_large / (szz_large + szz_small),
f_p the same for the pressure, f_zz - c, and the layer drift w_s (mm/s), each with the standard
error of the layer samples. A share that followed the fall of w_s at a fixed c would be the
state variable the segregation closure is missing. Needs Debian's python3-h5py.
"""
import h5py, numpy as np, sys
run=sys.argv[1]; wins=[tuple(map(float,w.split(':'))) for w in sys.argv[2].split(',')]
L=h5py.File(run+'/data.h5','r')['layers']; t=L['t'][()]; dt=L['interval_s'][()]
g=lambda n:L[n][()]
c=g('all/c'); szl=g('large/szz'); szs=g('small/szz'); sza=g('all/szz'); pl=g('large/p'); ps=g('small/p'); pa=g('all/p')
nl=g('large/count'); ns=g('small/count')
ws=(g('large/dz_mean')-g('small/dz_mean'))/np.maximum(dt[:,None],1e-30)
sl=slice(3,16)
print(run)
print('window c_bin n  f_zz=szz_l/(szz_l+szz_s)  f_p  (f_zz-c)  ws_mm_s')
for lo,hi in wins:
  ks=[k for k in range(1,len(t)) if lo<t[k]<=hi]
  for b0 in np.arange(0.2,0.9,0.1):
    F=[];Fp=[];C=[];W=[]
    for k in ks:
      for j in range(3,16):
        cc=c[k-1,j]
        if not (b0<=cc<b0+0.1) or nl[k-1,j]<3 or ns[k-1,j]<3: continue
        den=szl[k,j]+szs[k,j]
        if den<=0: continue
        F.append(szl[k,j]/den); Fp.append(pl[k,j]/(pl[k,j]+ps[k,j])); C.append(c[k,j]); W.append(ws[k,j]*1e3)
    if len(F)<5: continue
    F,Fp,C,W=map(np.array,(F,Fp,C,W))
    se=lambda x:x.std(ddof=1)/np.sqrt(len(x))
    print(f'{lo:g}-{hi:g} {b0:.1f} {len(F):4d} {F.mean():.3f}+-{se(F):.3f} {Fp.mean():.3f} {np.mean(F-C):+.3f}+-{se(F-C):.3f} {W.mean():.2f}+-{se(W):.2f}')
