// scratch prototype (not committed)
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

fn ou_v2(n: usize, seed: u64, gamma: f64, dt: f64) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let a = (-gamma * dt).exp();
    let s = (1.0 - a * a).sqrt();
    let mut v: f64 = StandardNormal.sample(&mut rng);
    (0..n)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut rng);
            v = a * v + s * e;
            v * v
        })
        .collect()
}

fn ar1_g(n: usize, seed: u64, rho: f64) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let s = (1.0 - rho * rho).sqrt();
    let mut v: f64 = StandardNormal.sample(&mut rng);
    (0..n)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut rng);
            v = rho * v + s * e;
            1.0 + 0.1 * v
        })
        .collect()
}
fn sem(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
}

// fine means from series: B blocks, S sub-blocks each
fn fine(x: &[f64], b: usize, s: usize) -> (Vec<f64>, Vec<f64>) {
    let spb = x.len() / b;
    let mut sums = vec![0.0; b * s];
    let mut cnt = vec![0.0; b * s];
    for (k, v) in x.iter().enumerate() {
        let blk = (k / spb).min(b - 1);
        let j = ((k - blk * spb) * s / spb).min(s - 1);
        sums[blk * s + j] += v;
        cnt[blk * s + j] += 1.0;
    }
    (sums, cnt)
}

fn levels(sums: &[f64], cnt: &[f64]) -> Vec<(usize, f64, f64)> {
    // (n blocks, stderr, block length in samples)
    let mut s = sums.to_vec();
    let mut c = cnt.to_vec();
    let mut out = vec![];
    while s.len() >= 2 {
        let means: Vec<f64> = s.iter().zip(&c).map(|(a, b)| a / b).collect();
        let len = c.iter().sum::<f64>() / c.len() as f64;
        out.push((s.len(), sem(&means), len));
        s = s.chunks_exact(2).map(|p| p[0] + p[1]).collect();
        c = c.chunks_exact(2).map(|p| p[0] + p[1]).collect();
    }
    out
}

fn obm(x: &[f64], m: usize) -> f64 {
    // overlapping batch means, batch length m samples (Meketon & Schmeiser 1984)
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut cs = vec![0.0; n + 1];
    for i in 0..n {
        cs[i + 1] = cs[i] + x[i];
    }
    let nb = n - m + 1;
    let mut ss = 0.0;
    for j in 0..nb {
        let bm = (cs[j + m] - cs[j]) / m as f64;
        ss += (bm - mean).powi(2);
    }
    // var of mean
    let var_batch = ss * m as f64 / ((n - m) as f64 * nb as f64);
    var_batch.sqrt()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let steps: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(4992);
    let gauss = args.get(3).is_some();
    let dt: f64 = 0.01;
    let gamma: f64 = 0.2;
    let names = [
        "old32",
        "fix16",
        "fix8",
        "fix4",
        "obm_b8",
        "obm_b4",
        "tau_fit",
        "sokal",
        "rule8",
        "rule4",
        "taulev8",
        "taulev16",
        "ideal_rel",
        "exact",
    ];
    let mut hits = vec![0u64; names.len()];
    let mut sum_z2 = vec![0f64; names.len()];
    for seed in 0..seeds {
        let x = if gauss {
            ar1_g(steps, seed + 1, (-2.0 * gamma * dt).exp())
        } else {
            ou_v2(steps, seed + 1, gamma, dt)
        };
        let mean = x.iter().sum::<f64>() / steps as f64;
        let (s, c) = fine(&x, 32, 32);
        let lv = levels(&s, &c);
        let get = |n: usize| lv.iter().find(|l| l.0 == n).unwrap().1;
        let mut errs = vec![get(32), get(16), get(8), get(4)];
        errs.push(obm(&x, steps / 8));
        errs.push(obm(&x, steps / 4));
        // tau fit: exponential model s^2(b) n... Var(block mean of b) = 2 A tau/b [1 - tau/b (1-e^{-b/tau})]
        // variance of mean estimate from level: s_l^2 * n_l ~ Var_b (b = T/n) ; fit tau, A by scan over tau
        let tot = steps as f64 * dt;
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for it in 0..400 {
            let tau = 0.001 * (1.03f64).powi(it);
            let g = |b: f64| (2.0 * tau / b) * (1.0 - tau / b * (1.0 - (-b / tau).exp()));
            // weights 1/var of s^2: (s^2)^2 * 2/(n-1)
            let (mut num, mut den) = (0.0, 0.0);
            let pts: Vec<(f64, f64, f64)> = lv
                .iter()
                .filter(|l| l.0 >= 4)
                .map(|l| {
                    let b = tot / l.0 as f64;
                    let y = l.1 * l.1 * l.0 as f64; // ~ Var_b * n/(n-1) ... approx
                    let corr = 1.0 - g(tot) / g(b); // E[s^2]*n ~ Var_b - Var_T... approx
                    (g(b) * corr, y, 2.0 / (l.0 as f64 - 1.0))
                })
                .collect();
            // A = sum(w g y)/sum(w g^2) with w=1/(rel^2 (A g)^2) ~ 1/(rel^2 g^2)
            for (gg, y, r) in &pts {
                let w = 1.0 / (r * gg * gg);
                num += w * gg * y;
                den += w * gg * gg;
            }
            let a = num / den;
            let chi: f64 = pts
                .iter()
                .map(|(gg, y, r)| (y - a * gg).powi(2) / (r * (a * gg).powi(2)))
                .sum();
            if chi < best.0 {
                best = (chi, tau, a);
            }
        }
        let (_, tau, a) = best;
        let g_t = (2.0 * tau / tot) * (1.0 - tau / tot * (1.0 - (-tot / tau).exp()));
        errs.push((a * g_t).sqrt());
        // Sokal windowed tau_int on 1024 fine means
        let fm: Vec<f64> = s.iter().zip(&c).map(|(a, b)| a / b).collect();
        let n = fm.len();
        let fmean = fm.iter().sum::<f64>() / n as f64;
        let c0 = fm.iter().map(|v| (v - fmean).powi(2)).sum::<f64>() / n as f64;
        let mut tint = 0.5;
        for t in 1..n / 2 {
            let ct = (0..n - t)
                .map(|i| (fm[i] - fmean) * (fm[i + t] - fmean))
                .sum::<f64>()
                / n as f64;
            tint += ct / c0;
            if t as f64 >= 5.0 * tint {
                break;
            }
        }
        errs.push((2.0 * tint * c0 / n as f64).sqrt());
        // dof-aware rule draft: plateau at level l (n_l>=min) if every coarser level m with n_m >= 4 has
        // s_m <= s_l + 2 * delta_combined; and >= 2 coarser levels. Else coarsest level with n >= nmin.
        for nmin in [8usize, 4] {
            let usable: Vec<&(usize, f64, f64)> = lv.iter().filter(|l| l.0 >= 4).collect();
            let mut pick = None;
            for (i, l) in usable.iter().enumerate() {
                if l.0 < nmin {
                    break;
                }
                let coarser = &usable[i + 1..];
                if coarser.len() < 2 {
                    break;
                }
                let dl = l.1 / (2.0 * (l.0 as f64 - 1.0)).sqrt();
                if coarser.iter().all(|m| {
                    let dm = m.1 / (2.0 * (m.0 as f64 - 1.0)).sqrt();
                    m.1 <= l.1 + 2.0 * (dl * dl + dm * dm).sqrt()
                }) {
                    pick = Some(l.1);
                    break;
                }
            }
            errs.push(pick.unwrap_or_else(|| get(nmin)));
        }
        for kmin in [8usize, 16] {
            let lev = lv
                .iter()
                .filter(|l| l.0 >= kmin)
                .find(|l| l.2 * dt >= 10.0 * tau);
            errs.push(match lev {
                Some(l) => l.1,
                None => (a * g_t).sqrt(),
            });
        }
        let truth = if gauss {
            0.1 * (2.0 * 2.5 / tot).sqrt()
        } else {
            (0.2f64 * 50.0 / tot).sqrt()
        };
        errs.push(truth * mean);
        errs.push(truth);
        for (k, e) in errs.iter().enumerate() {
            let z = (mean - 1.0) / e;
            if z.abs() > 2.0 {
                hits[k] += 1;
            }
            sum_z2[k] += z * z;
        }
    }
    for (k, nme) in names.iter().enumerate() {
        let f = hits[k] as f64 / seeds as f64;
        println!(
            "{nme:8} |z|>2: {:.4} +- {:.4}  <z^2> {:.3}",
            f,
            (f * (1.0 - f) / seeds as f64).sqrt(),
            sum_z2[k] / seeds as f64
        );
    }
}
