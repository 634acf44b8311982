# Exact (rational) check of the order conditions of src/tableau.rs, parsed from the source.
# Usage: python3 crates/ode/scripts/check_tableau_exact.py  (all residuals must print 0)
import re
from fractions import Fraction as F
src=open(__import__('os').path.join(__import__('os').path.dirname(__file__), '..', 'src', 'tableau.rs')).read()
src=src.split('#[cfg(test)]')[0]
def ev(e):
    e=e.strip().replace('\n',' ')
    e=re.sub(r'(\d+)\.0\b',r'F(\1)',e)
    e=re.sub(r'(?<![\w.])(\d+)(?![\w.(])',r'F(\1)',e)
    return eval(e)
consts={}
for m in re.finditer(r'const (A\w+): f64 =(.*?);',src,re.S):
    consts[m.group(1)]=ev(m.group(2))
def arr(name):
    m=re.search(r'pub const '+name+r': \[[^=]*= \[(.*?)\n\];',src,re.S)
    return m.group(1)
C=[ev(x) for x in arr('C').split(',') if x.strip()]
BH=[ev(x) for x in arr('B_HAT').split(',') if x.strip()]
E=[ev(x) for x in arr('E').split(',') if x.strip()]
rows=re.findall(r'\[(A\w+|z)(?:, (?:A\w+|z))*\]',src)
Ablk=src[src.index('pub const A:'):]
Ablk=Ablk[:Ablk.index('};')]
Ablk=re.sub(r'\s+',' ',Ablk)
Arows=[r.strip().rstrip(',') for r in re.findall(r'\[ ?((?:A\w+|z)(?:, (?:A\w+|z))*,?) ?\]',Ablk)]
A=[[consts[t] if t!='z' else F(0) for t in r.split(', ')] for r in Arows]
assert len(A)==12
B=A[8][:9]
Rtxt=arr('R')
R=[]
for blk in re.findall(r'\[(.*?)\]',Rtxt,re.S):
    if '0.0; 6' in blk: R.append([F(0)]*6)
    else: R.append([ev(x) for x in blk.split(',') if x.strip()])
assert len(R)==12
# trees
trees=[(1,())]
for n in range(2,8):
    out=[]
    def ms(rem,mi,cur):
        if rem==0: out.append(tuple(cur)); return
        for i in range(mi,len(trees)):
            if trees[i][0]<=rem: ms(rem-trees[i][0],i,cur+[i])
    ms(n-1,0,[])
    trees+= [(n,c) for c in out]
def elem(s):
    phi=[];gam=[]
    for (o,ch) in trees:
        v=[F(1)]*s; g=F(o)
        for c in ch:
            g*=gam[c]
            v=[v[i]*sum(A[i][j]*phi[c][j] for j in range(s)) for i in range(s)]
        phi.append(v);gam.append(g)
    return phi,gam
print('rowsum', max(abs(sum(A[i])-C[i]) for i in range(12)))
phi,gam=elem(9)
def res(w,maxo,th=F(1)):
    return max(abs(sum(w[i]*phi[k][i] for i in range(len(w)))-th**trees[k][0]/gam[k]) for k in range(len(trees)) if trees[k][0]<=maxo)
print('B o6',res(B,6),'o7',float(res(B,7)))
print('BH o5',res(BH,5),'o6',float(res(BH,6)))
print('E', max(abs(E[i]-(BH[i]-B[i])) for i in range(9)))
phi,gam=elem(12)
for th in [F(1,10),F(1,2),F(1)]:
    w=[sum(R[i][j]*th**(j+1) for j in range(6)) for i in range(12)]
    print('interp',th,float(res(w,6,th)))
