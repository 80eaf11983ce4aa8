import csv, numpy as np
from scipy import stats
def load(p):
    out={}
    for r in csv.DictReader(open(p)):
        out.setdefault(r['policy'],{})[(r['suite_scenario'].split(':')[0], r['seed'])]=r
    return out
a=load('docs/results/2026-12-24/reflex_range/gain03/episodes.csv'); b=load('docs/results/2026-12-24/reflex_range/gain10/episodes.csv')
def ci(x):
    m=x.mean(); h=stats.t.ppf(0.975,len(x)-1)*x.std(ddof=1)/np.sqrt(len(x)); return f"{m:+.3f} [{m-h:+.3f}, {m+h:+.3f}]"
for pol in ['escape:0.5:0:0.05:1.0','models/ppo_residual.zip']:
    ka=a[pol]; kb=b[pol]; keys=sorted(set(ka)&set(kb))
    for m in ['success','impulse_ns','peak_force_n']:
        x=np.array([float(kb[k][m]=='True' if m=='success' else kb[k][m]) - float(ka[k][m]=='True' if m=='success' else ka[k][m]) for k in keys])
        print(pol, m, len(keys), 'gain 1.0 - gain 0.3:', ci(x), 'means', round(np.mean([float(ka[k][m]=='True' if m=='success' else ka[k][m]) for k in keys]),3), round(np.mean([float(kb[k][m]=='True' if m=='success' else kb[k][m]) for k in keys]),3))
# clone at 1.0 vs teacher at 0.3
ka=a['escape:0.5:0:0.05:1.0']; kb=b['models/ppo_residual.zip']; keys=sorted(set(ka)&set(kb))
for m in ['success','impulse_ns','peak_force_n']:
    f=lambda r: float(r[m]=='True') if m=='success' else float(r[m])
    print('clone@1.0 - teacher@0.3', m, ci(np.array([f(kb[k])-f(ka[k]) for k in keys])))
