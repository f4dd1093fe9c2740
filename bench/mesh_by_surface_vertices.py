#!/usr/bin/env python3
"""Where a mesh's bulk quality is lost: the radius ratio (3r/R) of its
tetrahedra grouped by how many of their vertices lie on a surface triangle,
and the quality of the surface triangles (2r/R, smallest angle).

    python3 bench/mesh_by_surface_vertices.py MODEL.mesh

Needs numpy (Debian: python3-numpy). Reads Medit .mesh as geo-mesh writes it.
"""
import sys, numpy as np
def read_medit(path):
    lines=open(path).read().split('\n'); i=0; V=T=F=None
    while i<len(lines):
        w=lines[i].strip()
        if w=='Vertices':
            n=int(lines[i+1]); V=np.loadtxt(lines[i+2:i+2+n])[:,:3]; i+=2+n; continue
        if w=='Tetrahedra':
            n=int(lines[i+1]); T=np.loadtxt(lines[i+2:i+2+n],dtype=np.int64); i+=2+n; continue
        if w=='Triangles':
            n=int(lines[i+1]); F=np.loadtxt(lines[i+2:i+2+n],dtype=np.int64); i+=2+n; continue
        i+=1
    return V,T,F
V,T,F=read_medit(sys.argv[1])
p=V[T[:,:4]-1]
a=p[:,1]-p[:,0]; b=p[:,2]-p[:,0]; c=p[:,3]-p[:,0]
det=np.einsum('ij,ij->i',a,np.cross(b,c))
area2=sum(np.linalg.norm(x,axis=1) for x in [np.cross(b,c),np.cross(c,a),np.cross(a,b),np.cross(b-a,c-a)])
N=np.linalg.norm((a*a).sum(1)[:,None]*np.cross(b,c)+(b*b).sum(1)[:,None]*np.cross(c,a)+(c*c).sum(1)[:,None]*np.cross(a,b),axis=1)
rr=6*det*np.abs(det)/(area2*N)
surf=np.zeros(len(V),bool); surf[F[:,:3].ravel()-1]=True
ns=surf[T[:,:4]-1].sum(1)
edges=np.stack([np.linalg.norm(x,axis=1) for x in [a,b,c,b-a,c-a,c-b]],1)
lmean=edges.mean(1)
print("all: n %d p5 %.3f med %.3f"%(len(rr),np.percentile(rr,5),np.median(rr)))
for k in range(5):
    m=ns==k
    if m.sum(): print(" %d surface vertices: %6d tets (%4.1f%%) p5 %.3f med %.3f  mean edge %.0f"%(k,m.sum(),100*m.mean(),np.percentile(rr[m],5),np.median(rr[m]),np.median(lmean[m])))
# size ratio between neighbours: ratio of max/min edge
print("aspect lmax/lmin median %.2f"%np.median(edges.max(1)/edges.min(1)))
# surface triangles: quality 2r/R (1 equilateral) and min angle
q=V[F[:,:3]-1]
e0=np.linalg.norm(q[:,1]-q[:,2],axis=1); e1=np.linalg.norm(q[:,2]-q[:,0],axis=1); e2=np.linalg.norm(q[:,0]-q[:,1],axis=1)
s=(e0+e1+e2)/2; area=np.sqrt(np.maximum(s*(s-e0)*(s-e1)*(s-e2),0))
r=area/s; R=e0*e1*e2/(4*area)
tq=2*r/R
ang=np.degrees(np.arccos(np.clip((e1**2+e2**2-e0**2)/(2*e1*e2),-1,1)))
ang=np.minimum(ang,np.degrees(np.arccos(np.clip((e0**2+e2**2-e1**2)/(2*e0*e2),-1,1))))
ang=np.minimum(ang,np.degrees(np.arccos(np.clip((e0**2+e1**2-e2**2)/(2*e0*e1),-1,1))))
print("triangles: %d  2r/R p5 %.3f med %.3f  min angle p5 %.1f med %.1f"%(len(tq),np.percentile(tq,5),np.median(tq),np.percentile(ang,5),np.median(ang)))
