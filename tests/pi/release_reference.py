#!/usr/bin/env python3
# Independent fine-step reference for the release interval t1 -> t2 of the chapter-4 base case (docs/path-
# integration.md section 2.2): Euler-Maruyama of eqs 4.22 and 4.8 in the dimensionless units of docs/stick-slip.md,
# from the leave point (x0, omega~) of eq 4.23, deterministic mu1. Nothing sticks in this interval (the rock cannot
# hold the bit, eq 4.21), so only the sign of the friction matters. mode "true": sgn(u) friction, the finite
# reversed friction below u = 0; "reflect": u = 0 a reflecting line (the limit of an infinite reversed friction).
# Usage: /usr/bin/python3 tests/pi/release_reference.py coulomb|exponential true|reflect steps paths seed
#        leave_phase_rad marked_interval   (e.g. coulomb true 16000 40000 11 3.570119 0.316337; about 1 minute)
# Prints the mean and std of x and x' at t2 and the share of paths that reached u = 0.
import numpy as np, sys
law, mode, nsteps, paths, seed = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
phase = float(sys.argv[6]); interval = float(sys.argv[7])
c=0.344977; w=0.4; fa=1.179625; fs=1.557104; f0=0.294906; om1=1.2; G=2*np.pi*2e-4
scale = fs/0.3; omn=3.130319
def fk(u):
    if law=="coulomb": return np.full_like(u, scale*0.21)
    return scale*(0.21+0.09*np.exp(-0.3*2*np.pi*omn*np.abs(u)))
x0 = fa+fs-c*w
rng=np.random.default_rng(seed)
x=np.full(paths,x0); v=np.full(paths,w); h=interval/nsteps
touched=np.zeros(paths,bool)
for k in range(nsteps):
    t=k*h
    u=w-v
    s=np.where(u>=0,1.0,-1.0)
    a=fa+f0*np.sin(phase+om1*t)+s*fk(u)-c*v-x
    dW=rng.standard_normal(paths)*np.sqrt(G*h)
    x=x+h*v
    v=v+h*a+dW
    if mode=="reflect":
        v=np.where(v>w,2*w-v,v)
    touched|= v>w
print(law,mode,nsteps,paths,"mean_x %.6f std_x %.6f mean_v %.6f std_v %.6f touched %.3f"%(x.mean(),x.std(),v.mean(),v.std(),touched.mean()))
