import math, sys
n=int(sys.argv[1]); s=5.670374419e-8
# faces of unit cube, inward normals: (origin,u,v) with normal=u x v inward
faces=[((0,0,0),(1,0,0),(0,1,0)),  # floor z=0 normal +z
       ((0,0,1),(0,1,0),(1,0,0)),  # ceiling normal -z
       ((0,0,0),(0,1,0),(0,0,1)),  # x- normal +x
       ((1,0,0),(0,0,1),(0,1,0)),  # x+ normal -x
       ((0,0,0),(0,0,1),(1,0,0)),  # y- normal +y
       ((0,1,0),(1,0,0),(0,0,1))]  # y+ normal -y
def add(a,b): return (a[0]+b[0],a[1]+b[1],a[2]+b[2])
def sub(a,b): return (a[0]-b[0],a[1]-b[1],a[2]-b[2])
def mul(a,k): return (a[0]*k,a[1]*k,a[2]*k)
def dot(a,b): return a[0]*b[0]+a[1]*b[1]+a[2]*b[2]
def cross(a,b): return (a[1]*b[2]-a[2]*b[1],a[2]*b[0]-a[0]*b[2],a[0]*b[1]-a[1]*b[0])
els=[]
for f,(o,u,v) in enumerate(faces):
    nrm=cross(u,v)
    for i in range(n):
        for j in range(n):
            c=add(o,add(mul(u,i/n),mul(v,j/n)))
            du=mul(u,1/n); dv=mul(v,1/n)
            poly=[c,add(c,du),add(add(c,du),dv),add(c,dv)]
            els.append((f,c,du,dv,nrm,poly))
g=(0.5-0.5/math.sqrt(3),0.5+0.5/math.sqrt(3))
def ff_point(r,nr,poly):
    # exact point-to-polygon; polygon fully in front (cube faces, distinct planes or same plane->0)
    tot=0
    m=len(poly)
    for k in range(m):
        a=sub(poly[k],r); b=sub(poly[(k+1)%m],r)
        gv=cross(a,b); L=math.sqrt(dot(gv,gv))
        if L==0: continue
        tot+=math.atan2(L,dot(a,b))*dot(nr,gv)/L
    return max(-tot/(2*math.pi),0.0)
N=len(els); A=1.0/(n*n)
F=[[0.0]*N for _ in range(N)]
for i,(fi,ci,dui,dvi,ni,_) in enumerate(els):
    pts=[add(ci,add(mul(dui,a),mul(dvi,b))) for a in g for b in g]
    for j,(fj,cj,duj,dvj,nj,pj) in enumerate(els):
        if fj==fi: continue
        F[i][j]=sum(ff_point(p,ni,pj) for p in pts)/4
rs=[sum(r) for r in F]; print('row sum min/max',min(rs),max(rs))
eps={0:0.8,1:0.5}; T={0:400,1:300}
J=[0.0]*N
for it in range(400):
    for i,(fi,*_) in enumerate(els):
        H=sum(F[i][j]*J[j] for j in range(N))
        J[i]= eps[fi]*s*T[fi]**4+(1-eps[fi])*H if fi<2 else H
net=[0]*6; Hs=[0]*6
for i,(fi,*_) in enumerate(els):
    H=sum(F[i][j]*J[j] for j in range(N)); net[fi]+=(J[i]-H)*A; Hs[fi]+=H*A
print('net floor',net[0],'ceil',net[1],'wall T',(Hs[2]/s)**.25, (Hs[3]/s)**.25)
