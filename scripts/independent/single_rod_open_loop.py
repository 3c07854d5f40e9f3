# An implementation of model.md section 9's preset single-rod-open-loop written
# from the specification alone (no code shared with hydroservo): plain Python,
# RK4 with 10 substeps per 1 ms sample, u held over each sample. Prints
# t [s], x_p [m], v [m/s], p_A [Pa], p_B [Pa] at t = 0, 1, 2, 3, 4 s; the
# test crates/hydroservo-cli/tests/single_rod.rs pins these numbers.
import math
D,d=0.063,0.036
AA=math.pi*D*D/4; AB=math.pi*(D*D-d*d)/4; al=AB/AA
M,FL,B=500.0,5000.0,2000.0
S,VA0,VB0,beta,CL=0.5,1e-4,1e-4,1e9,1e-13
Kv=(40e-3/60)/math.sqrt(35e5); dptr=1e5
ps,pt=160e5,1e5
kstop,cstop=1e8,2e5
def s(dp):
    return dp/math.sqrt(dptr) if abs(dp)<dptr else math.copysign(math.sqrt(abs(dp)),dp)
def phi(p):
    if p>=10e5: return 1.0
    if p<=0: return 0.0
    z=p/10e5; return z*z*(3-2*z)
def rhs(y,u):
    x,v,pa,pb=y
    u=max(-1,min(1,u))
    if u>=0: qa=Kv*u*s(ps-pa); qb=Kv*u*s(pb-pt)
    else: qa=Kv*u*s(pa-pt); qb=Kv*u*s(ps-pb)
    va=max(VA0+AA*x,0.01*VA0); vb=max(VB0+AB*(S-x),0.01*VB0)
    leak=CL*(pa-pb)
    na=qa-AA*v-leak; nb=AB*v-qb+leak
    dpa=(phi(pa) if na<0 else 1)*beta/va*na
    dpb=(phi(pb) if nb<0 else 1)*beta/vb*nb
    stop=0.0
    if x<0: stop=max(0.0,kstop*(-x)-cstop*v)
    if x>S: stop=-max(0.0,kstop*(x-S)+cstop*v)
    F=AA*pa-AB*pb-B*v+stop
    return [v,(F-FL)/M,dpa,dpb]
a2=al*al
pa0=(FL+AB*(pt+a2*ps))/(AA+a2*AB); pb0=pt+a2*(ps-pa0)
y=[0.25,0.0,pa0,pb0]
fs=1000; n=10; h=1/fs/n
out={}
for k in range(4000+1):
    t=k/fs
    if k%1000==0: out[k//1000]=list(y)
    if k==4000: break
    u=0.15*math.sin(math.pi*t)
    for i in range(n):
        k1=rhs(y,u); k2=rhs([a+0.5*h*b for a,b in zip(y,k1)],u)
        k3=rhs([a+0.5*h*b for a,b in zip(y,k2)],u); k4=rhs([a+h*b for a,b in zip(y,k3)],u)
        y=[a+h/6*(b+2*c+2*dd+e) for a,b,c,dd,e in zip(y,k1,k2,k3,k4)]
for k,v in out.items(): print(k, repr(v[0]), repr(v[1]), repr(v[2]), repr(v[3]))
