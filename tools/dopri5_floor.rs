//! What one DOPRI5 step of the heave model costs at least on this machine (issue 17): the same
//! method, PI controller (one ln and one exp per step) and tolerances as `wecstudy`, on stack
//! arrays of a fixed size, with no events, no dense output and no recording. The model has the
//! shape of the built-in buoy's (a Hermite grid excitation, five radiation states in one real
//! and two complex modes, quadratic drag, a linear damper), with illustrative values; its sea
//! is not wecstudy's, so compare the time per step, not the number of steps. Not part of the
//! crate:
//!
//!     rustc -C opt-level=3 -C codegen-units=1 tools/dopri5_floor.rs -o /tmp/dopri5_floor
//!     /tmp/dopri5_floor
use std::time::Instant;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

struct Model {
    grid: Vec<f64>,
    inv_dt: f64,
    dt: f64,
    xmax: f64,
    m_inv: f64,
    c33: f64,
    kd: f64,
    b: f64,
    p: f64,
    bp: f64,
    cp: f64,
    al: [f64; 2],
    be: [f64; 2],
    b0: [f64; 2],
    b1: [f64; 2],
    c0: [f64; 2],
    c1: [f64; 2],
}

impl Model {
    #[inline(always)]
    fn rhs<const N: usize>(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        let x = (t.max(0.0) * self.inv_dt).min(self.xmax);
        let i = (x as i64) as usize;
        let s = x - i as i64 as f64;
        let (s2, s3) = (s * s, s * s * s);
        let g = &self.grid[2 * i..2 * i + 4];
        let f = (2.0 * s3 - 3.0 * s2 + 1.0) * g[0]
            + (s3 - 2.0 * s2 + s) * self.dt * g[1]
            + (-2.0 * s3 + 3.0 * s2) * g[2]
            + (s3 - s2) * self.dt * g[3];
        let (q, v) = (y[0], y[1]);
        dy[2] = self.p * y[2] + self.bp * v;
        let mut mu = -(self.cp * y[2]);
        for k in 0..2 {
            let (z0, z1) = (y[3 + 2 * k], y[4 + 2 * k]);
            dy[3 + 2 * k] = self.al[k] * z0 + self.be[k] * z1 + self.b0[k] * v;
            dy[4 + 2 * k] = -self.be[k] * z0 + self.al[k] * z1 + self.b1[k] * v;
            mu -= self.c0[k] * z0 + self.c1[k] * z1;
        }
        let drag = -self.kd * v.abs() * v;
        let tot = f - self.c33 * q + mu + drag - self.b * v;
        dy[0] = v;
        dy[1] = self.m_inv * tot;
        if N > 7 {
            dy[7] = f * v;
            dy[8] = -mu * v;
            dy[9] = -drag * v;
            dy[10] = self.b * v * v;
        }
    }
}

fn run<const N: usize>(m: &Model, t_end: f64, rtol: f64, atol: f64) -> (usize, usize, f64) {
    let mut y = [0.0; N];
    let mut t = 0.0;
    let mut h = 1e-3;
    let mut k = [[0.0; N]; 7];
    m.rhs(t, &y, &mut k[0]);
    let (mut acc, mut rej) = (0, 0);
    let mut ln_facold = -9.210340371976182f64;
    let mut last_rej = false;
    let nerr = 7;
    while t < t_end {
        if h > t_end - t {
            h = t_end - t;
        }
        let mut ys = [0.0; N];
        for i in 0..N {
            ys[i] = y[i] + h * A21 * k[0][i];
        }
        let mut kk = [0.0; N];
        m.rhs(t + 0.2 * h, &ys, &mut kk);
        k[1] = kk;
        for i in 0..N {
            ys[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
        }
        m.rhs(t + 0.3 * h, &ys, &mut kk);
        k[2] = kk;
        for i in 0..N {
            ys[i] = y[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
        }
        m.rhs(t + 0.8 * h, &ys, &mut kk);
        k[3] = kk;
        for i in 0..N {
            ys[i] = y[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
        }
        m.rhs(t + 8.0 / 9.0 * h, &ys, &mut kk);
        k[4] = kk;
        for i in 0..N {
            ys[i] = y[i]
                + h * (A61 * k[0][i]
                    + A62 * k[1][i]
                    + A63 * k[2][i]
                    + A64 * k[3][i]
                    + A65 * k[4][i]);
        }
        m.rhs(t + h, &ys, &mut kk);
        k[5] = kk;
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        m.rhs(t + h, &y1, &mut kk);
        k[6] = kk;
        let mut err = 0.0;
        for i in 0..nerr {
            let e = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
            let sc = atol + rtol * y[i].abs().max(y1[i].abs());
            err += (e / sc) * (e / sc);
        }
        let err = (err / nerr as f64).sqrt();
        if err <= 1.0 {
            acc += 1;
            t += h;
            y = y1;
            k[0] = k[6];
            let ln_err = err.ln();
            let fac = ((0.17 * ln_err - 0.04 * ln_facold).exp() / 0.9).clamp(0.1, 5.0);
            let mut hn = h / fac;
            if last_rej {
                hn = hn.min(h);
            }
            ln_facold = ln_err.max(-9.210340371976182);
            last_rej = false;
            h = hn;
        } else {
            rej += 1;
            last_rej = true;
            h /= ((0.17 * err.ln()).exp() / 0.9).min(5.0);
        }
    }
    (acc, rej, y[0])
}

fn main() {
    let dt = 0.0233;
    let t_end = 1200.0;
    let np = (t_end / dt) as usize + 4;
    let mut grid = vec![0.0; 2 * np];
    // A few components of a sea around 0.8 rad/s, force ~1e5 N (the values matter little).
    let comps: Vec<(f64, f64, f64)> = (0..40)
        .map(|j| {
            (
                0.4 + 0.03 * j as f64,
                3e4 * (-(0.03 * j as f64 - 0.4).powi(2) / 0.05).exp(),
                1.7 * j as f64,
            )
        })
        .collect();
    for i in 0..np {
        let t = i as f64 * dt;
        let (mut f, mut d) = (0.0, 0.0);
        for &(w, a, ph) in &comps {
            f += a * (w * t + ph).cos();
            d -= a * w * (w * t + ph).sin();
        }
        grid[2 * i] = f;
        grid[2 * i + 1] = d;
    }
    let m = Model {
        grid,
        inv_dt: 1.0 / dt,
        dt,
        xmax: (np - 2) as f64,
        m_inv: 1.0 / 85e3,
        c33: 5.05e5,
        kd: 0.5 * 1025.0 * 0.2 * 50.27,
        b: 2e5,
        p: -0.9,
        bp: 1.0,
        cp: 4e4,
        al: [-0.5, -0.3],
        be: [1.2, 2.5],
        b0: [2.0, 2.0],
        b1: [0.0, 0.0],
        c0: [3e4, 1e4],
        c1: [1e4, -5e3],
    };
    for _ in 0..2 {
        for (label, n) in [("7 states", 7), ("11 states (4 accumulators)", 11)] {
            let mut best = f64::INFINITY;
            let mut r = (0, 0, 0.0);
            for _ in 0..200 {
                let c = Instant::now();
                r = if n == 7 {
                    run::<7>(&m, t_end, 1e-4, 1e-5)
                } else {
                    run::<11>(&m, t_end, 1e-4, 1e-5)
                };
                best = best.min(c.elapsed().as_secs_f64());
            }
            let tried = (r.0 + r.1) as f64;
            println!(
                "{label}: best {:.3} ms, {} steps ({} rejected), {:.0} ns per step tried, {:.1} ns per RHS (q_end {:.3e})",
                best * 1e3,
                r.0,
                r.1,
                best / tried * 1e9,
                best / (6.0 * tried) * 1e9,
                r.2
            );
        }
    }
}
