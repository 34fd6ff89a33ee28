#!/usr/bin/env python3
"""Is the columns' segregation drift a function of the local gradient? (docs/calibration.md §14)

usage: drift_gradient_fit.py [RUN=WINDOWS ...]   (from the repository root; default: the two R_rho = 1.5 columns)

Bins the layer drift w_s of the homogeneous and the two-layer (segregated) start by c and time
window (scripts/column_layer_history.py) and fits, weighted by the bins' standard errors,
w_s = a + b (c - 0.5) [- K dc/dz [+ a_late]]: whether a gradient term, and then a late-window
offset, carry what the local c does not. Needs Debian's python3-numpy and python3-h5py.
The two-layer run is read from cases/closure/reference/column_H20_R1.5_two_layer/run.
"""
import subprocess, numpy as np, sys
def rows(run, wins):
    out=subprocess.run(['/usr/bin/python3','scripts/column_layer_history.py',run,'--windows',wins],capture_output=True,text=True).stdout.splitlines()
    i=[k for k,l in enumerate(out) if l.startswith('c_bin')][0]
    nw=len(wins.split(','))
    pts=[]
    for l in out[i+1:]:
        f=l.split(',')
        lo,hi=(float(x) for x in f[0].split('-'))
        for w in range(nw):
            v=f[1+4*w:5+4*w]
            if v[0]=='': continue
            pts.append((0.5*(lo+hi), float(v[0]), float(v[1]), float(v[2]), w, run))
    return pts
P=[]
# RUN=WINDOWS pairs on the command line; default the R_rho = 1.5 mixed and segregated starts.
pairs=[a.split('=',1) for a in sys.argv[1:]] or [('cases/closure/reference/column_H20_R1.5/run','1:5,5:12,12:25,25:61'),('cases/closure/reference/column_H20_R1.5_two_layer/run','2:6,6:12,12:25,25:61')]
for run,w in pairs:
    P+=rows(run,w)
P=np.array([(p[0],p[1],p[2],p[3],p[4],0) for p in P])
c,w,s,g,win,tl=P.T
def fit(X):
    W=1/s**2
    A=X*np.sqrt(W)[:,None]; b=w*np.sqrt(W)
    coef,res,_,_=np.linalg.lstsq(A,b,rcond=None)
    r=b-A@coef; chi2=(r**2).sum(); cov=np.linalg.inv(A.T@A)
    return coef, np.sqrt(np.diag(cov)), chi2, len(w)-X.shape[1]
one=np.ones_like(c)
for name,X in [('a+b(c-.5)',np.c_[one,c-0.5]),('a+b(c-.5)-K g',np.c_[one,c-0.5,-g]),('a+b(c-.5)-K g + late',np.c_[one,c-0.5,-g,(win==3).astype(float)])]:
    coef,se,chi2,dof=fit(X)
    print(name, np.round(coef,2), '+-', np.round(se,2), 'chi2/dof %.2f (%d)'%(chi2/dof,dof))
