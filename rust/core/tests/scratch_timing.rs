use morphwing_core::vlm::solver::induced_velocity_multi;
use morphwing_core::vlm::{assemble_normalwash, assemble_velocity, Lattice, SteadySolver};
use std::time::Instant;

fn wing(n: usize, tilt: f64) -> (Vec<f64>, Vec<usize>) {
    let nc = 8;
    let ns = n / nc;
    let mut corners = Vec::new();
    let mut strips = Vec::new();
    for j in 0..ns {
        let ya = -4.0 + 8.0 * j as f64 / ns as f64;
        let yb = -4.0 + 8.0 * (j + 1) as f64 / ns as f64;
        for i in 0..nc {
            let xl = -(i as f64) / nc as f64;
            let xt = -((i + 1) as f64) / nc as f64;
            let z = |y: f64| if y > 0.0 { y * tilt } else { 0.0 };
            corners.extend_from_slice(&[xl, ya, z(ya), xl, yb, z(yb), xt, ya, z(ya), xt, yb, z(yb)]);
            strips.push(j);
        }
    }
    (corners, strips)
}

#[test]
fn timing() {
    let n = 512;
    let (c, s) = wing(n, 0.0);
    let lat = Lattice::new(&c, &s, [-1.0, 0.0, 0.0]).unwrap();
    let mut a = vec![0.0; n * n];
    let t = Instant::now();
    for _ in 0..20 {
        assemble_normalwash(&lat, &mut a);
    }
    println!("assemble A {:.3} ms", t.elapsed().as_secs_f64() / 20.0 * 1e3);
    let mut w = vec![0.0; 3 * n * n];
    let fp = lat.force_points();
    let fx: Vec<f64> = fp.chunks(3).map(|p| p[0]).collect();
    let fy: Vec<f64> = fp.chunks(3).map(|p| p[1]).collect();
    let fz: Vec<f64> = fp.chunks(3).map(|p| p[2]).collect();
    let t = Instant::now();
    for _ in 0..20 {
        assemble_velocity(&lat, [&fx, &fy, &fz], &mut w);
    }
    println!("assemble W {:.3} ms", t.elapsed().as_secs_f64() / 20.0 * 1e3);
    for k in [1usize, 7, 12] {
        let g = vec![1.0; n * k];
        let mut out = vec![0.0; 3 * n * k];
        let t = Instant::now();
        for _ in 0..20 {
            induced_velocity_multi(&lat, [&fx, &fy, &fz], &g, k, &mut out);
        }
        println!(
            "matrix-free k={k} {:.3} ms",
            t.elapsed().as_secs_f64() / 20.0 * 1e3
        );
    }
    let t = Instant::now();
    let mut solver = SteadySolver::new(lat.clone()).unwrap();
    for _ in 0..9 {
        solver = SteadySolver::new(lat.clone()).unwrap();
    }
    println!("new {:.3} ms", t.elapsed().as_secs_f64() / 10.0 * 1e3);
    let onset: Vec<f64> = (0..n).flat_map(|_| [-70.0, 0.0, -3.0]).collect();
    let t = Instant::now();
    for _ in 0..20 {
        solver.solve(&onset, &onset, 1.0).unwrap();
    }
    println!(
        "direct solve {:.3} ms steps {}",
        t.elapsed().as_secs_f64() / 20.0 * 1e3,
        solver.system().last_refinements()
    );
    let (c2, s2) = wing(n, 1e-6);
    let lat2 = Lattice::new(&c2, &s2, [-1.0, 0.0, 0.0]).unwrap();
    let mut solver = Some(solver);
    let med = |mut v: Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2] * 1e3
    };
    let (mut tr, mut ts, mut tb, mut t7) = (vec![], vec![], vec![], vec![]);
    for it in 0..40 {
        let l = if it % 2 == 0 { lat2.clone() } else { lat.clone() };
        let t = Instant::now();
        let r = solver.take().unwrap().refit(l.clone()).unwrap();
        tr.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        r.solve(&onset, &onset, 1.0).unwrap();
        ts.push(t.elapsed().as_secs_f64());
        let oc: Vec<f64> = (0..7).flat_map(|_| onset.clone()).collect();
        let t = Instant::now();
        let _b = r.basis(&oc, &oc, 7).unwrap();
        t7.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let rb = r.rebuild(l).unwrap();
        tb.push(t.elapsed().as_secs_f64());
        solver = Some(rb);
    }
    println!(
        "refit {:.3} solve {:.3} basis7 {:.3} rebuild {:.3}",
        med(tr),
        med(ts),
        med(t7),
        med(tb)
    );
}
