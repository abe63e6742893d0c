//! A straightforward heap-per-step implementation of the same scheme, the
//! performance baseline the engine is measured against: every step
//! allocates a fresh binary heap, computes every approaching pair's contact
//! time with a logarithm, keeps real (not virtual) rod states with per-rod
//! clocks and draws its Gaussians from one sequential generator.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

#[derive(PartialEq)]
struct Ev(f64, usize, u32, u32);
impl Eq for Ev {}
impl PartialOrd for Ev {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Ev {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
    }
}

#[derive(Clone)]
pub struct Baseline {
    x: Vec<f64>,
    v: Vec<f64>,
    t: Vec<f64>,
    ver: Vec<u32>,
    length: f64,
    sigma: f64,
    r: f64,
    gamma: f64,
    dt: f64,
    kick: f64,
    rng: rand::rngs::StdRng,
    pub collisions: u64,
}

impl Baseline {
    pub fn new(x: Vec<f64>, v: Vec<f64>, p: &rodgas::Params, dt: f64) -> Self {
        let n = x.len();
        Self {
            x,
            v,
            t: vec![0.0; n],
            ver: vec![0; n],
            length: p.length,
            sigma: p.sigma,
            r: p.restitution,
            gamma: p.gamma,
            dt,
            kick: (p.bath_temperature / p.mass * (1.0 - (-2.0 * p.gamma * dt).exp())).sqrt(),
            rng: rand::rngs::StdRng::seed_from_u64(1),
            collisions: 0,
        }
    }

    /// Position and velocity of rod i at time `at` in the step.
    fn at(&self, i: usize, at: f64) -> (f64, f64) {
        let s = at - self.t[i];
        let d = (-self.gamma * s).exp();
        (
            self.x[i] + self.v[i] * (1.0 - d) / self.gamma,
            self.v[i] * d,
        )
    }

    fn contact(&self, i: usize, now: f64) -> Option<f64> {
        let n = self.x.len();
        let l = if i == 0 { n - 1 } else { i - 1 };
        let (xl, vl) = self.at(l, now);
        let (xr, vr) = self.at(i, now);
        let wrap = if i == 0 { self.length } else { 0.0 };
        let g = xr + wrap - xl - self.sigma;
        let u = vl - vr;
        if u <= 0.0 {
            return None;
        }
        let a = self.gamma * g.max(0.0) / u;
        if a >= 1.0 {
            return None;
        }
        let t = now - (1.0 - a).ln() / self.gamma;
        (t < self.dt).then_some(t)
    }

    pub fn step(&mut self) {
        let n = self.x.len();
        let mut heap = BinaryHeap::new();
        for i in 0..n {
            if let Some(t) = self.contact(i, 0.0) {
                let l = if i == 0 { n - 1 } else { i - 1 };
                heap.push(Ev(t, i, self.ver[l], self.ver[i]));
            }
        }
        while let Some(Ev(t, i, vl, vr)) = heap.pop() {
            let l = if i == 0 { n - 1 } else { i - 1 };
            if self.ver[l] != vl || self.ver[i] != vr {
                continue;
            }
            for k in [l, i] {
                let (x, v) = self.at(k, t);
                self.x[k] = x;
                self.v[k] = v;
                self.t[k] = t;
                self.ver[k] += 1;
            }
            let dv = 0.5 * (1.0 + self.r) * (self.v[l] - self.v[i]);
            self.v[l] -= dv;
            self.v[i] += dv;
            self.collisions += 1;
            for p in [l, (i + 1) % n] {
                if let Some(tc) = self.contact(p, t) {
                    let pl = if p == 0 { n - 1 } else { p - 1 };
                    heap.push(Ev(tc, p, self.ver[pl], self.ver[p]));
                }
            }
        }
        for i in 0..n {
            let (x, v) = self.at(i, self.dt);
            let g: f64 = StandardNormal.sample(&mut self.rng);
            self.x[i] = x;
            self.v[i] = v + self.kick * g;
            self.t[i] = 0.0;
        }
    }
}
