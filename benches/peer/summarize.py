"""Summary of benches/peer/compare.sh output: min over rounds per quantity, compound / peer
ratios of the minima and of the medians over rounds (this machine has slow and fast phases
of up to 2x: a side that never meets a fast phase in its rounds shows in the min ratio, not
in the median one), growth exponents of the N-link chains (N = 8 ... 64).
Usage: summarize.py run.jsonl"""
import json, sys, math, statistics
peer = {}; comp = {}; loads = []
peer_all = {}; comp_all = {}
for l in open(sys.argv[1]):
    try: d = json.loads(l)
    except Exception: continue
    if 'loadavg' in d: loads.append(d['loadavg']); continue
    if d.get('engine') == 'compound':
        for k, v in d['d'].items():
            if k.endswith('_us') and isinstance(v, dict):
                key = (d['model'], k)
                comp[key] = min(comp.get(key, 1e99), v['min'])
                comp_all.setdefault(key, []).append(v['min'])
    elif 'us' in d:
        key = (d['model'], d['quantity'])
        peer[key] = min(peer.get(key, 1e99), d['us'])
        peer_all.setdefault(key, []).append(d['us'])
print('load averages:', loads)
for k in sorted(peer): print('peer', k, round(peer[k], 3))
for k in sorted(comp): print('compound', k, round(comp[k], 3))
def ratio(cm, ck, pm, pk):
    c = comp.get((cm, ck)); p = peer.get((pm, pk))
    if not (c and p): return None
    med = statistics.median(comp_all[(cm, ck)]) / statistics.median(peer_all[(pm, pk)])
    return (c, p, c / p, med)
print('--- ratios (min over rounds; the ratio of the medians over rounds after it)')
rows = [('fourbar', 'forward_dynamics_us', 'fourbar', 'constraintDynamics'),
        ('fourbar', 'forward_dynamics_us', 'fourbar', 'mj_forward')]
for rb in ('panda', 'ur5'):
    rows += [(rb, 'terms_us', rb, 'crba+nle'), (rb, 'forward_dynamics_us', rb, 'aba')]
for n in (2, 8, 16, 32, 64):
    rows += [(f'chain{n}_open', 'terms_us', f'chain{n}_open', 'crba+nle'),
             (f'chain{n}_closed', 'forward_dynamics_us', f'chain{n}_closed', 'constraintDynamics')]
for r in rows:
    x = ratio(*r)
    if x: print(f'{r[0]:16s} {r[1]:22s} {x[0]:9.2f} us  vs {r[3]:20s} {x[1]:9.2f} us  ratio {x[2]:.2f}  median ratio {x[3]:.2f}')
def expo(model_fmt, key, src):
    pts = [(n, src.get((model_fmt.format(n), key))) for n in (8, 16, 32, 64)]
    pts = [(n, t) for n, t in pts if t]
    if len(pts) < 2: return None
    xs = [math.log(n) for n, _ in pts]; ys = [math.log(t) for _, t in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
print('exponents N>=8: compound open terms', expo('chain{}_open', 'terms_us', comp),
      'closed fd', expo('chain{}_closed', 'forward_dynamics_us', comp),
      '| pinocchio open crba+nle', expo('chain{}_open', 'crba+nle', peer),
      'closed cD', expo('chain{}_closed', 'constraintDynamics', peer))
comp_med = {k: statistics.median(v) for k, v in comp_all.items()}
peer_med = {k: statistics.median(v) for k, v in peer_all.items()}
print('exponents of the medians N>=8: compound open terms', expo('chain{}_open', 'terms_us', comp_med),
      'closed fd', expo('chain{}_closed', 'forward_dynamics_us', comp_med),
      '| pinocchio open crba+nle', expo('chain{}_open', 'crba+nle', peer_med),
      'closed cD', expo('chain{}_closed', 'constraintDynamics', peer_med))
for k in sorted(comp):
    if k[0] == 'loader': print('loader', k[1], comp[k])
