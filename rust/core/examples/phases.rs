#![allow(clippy::expect_used)]
use morphwing_core::vlm::{assemble_normalwash, assemble_velocity, linear::MixedLu, Lattice, SteadySolver};
use std::time::Instant;
fn main() {
    let n = 800;
    let (nc, ns) = (8, 100);
    let mut corners = vec![];
    let mut strips = vec![];
    for j in 0..ns {
        let ya = -4.0 + 8.0 * j as f64 / ns as f64;
        let yb = -4.0 + 8.0 * (j + 1) as f64 / ns as f64;
        for i in 0..nc {
            let xl = -(i as f64) / nc as f64;
            let xt = -((i + 1) as f64) / nc as f64;
            corners.extend_from_slice(&[xl, ya, 0.0, xl, yb, 0.0, xt, ya, 0.0, xt, yb, 0.0]);
            strips.push(j);
        }
    }
    let lat = Lattice::new(&corners, &strips, [-1.0, 0.0, 0.0]).expect("ok");
    for _ in 0..5 {
        let t = Instant::now();
        let mut a = vec![0.0; n * n];
        assemble_normalwash(&lat, &mut a);
        let t1 = t.elapsed();
        let lu = MixedLu::new(a, n).expect("ok");
        let t2 = t.elapsed();
        let fp = lat.force_points();
        let f: [Vec<f64>; 3] = [0, 1, 2].map(|k| fp.chunks(3).map(|p| p[k]).collect());
        let mut w = vec![0.0; 3 * n * n];
        assemble_velocity(&lat, [&f[0], &f[1], &f[2]], &mut w);
        let t3 = t.elapsed();
        let mut rhs = vec![1.0; n];
        lu.solve_in_place(&mut rhs, 1);
        let t4 = t.elapsed();
        let s = SteadySolver::new(lat.clone()).expect("ok");
        let t5 = t.elapsed();
        let mut sol = Default::default();
        s.solve_rigid([30.0, 0.0, 2.0], [0.0; 3], 1.2, &mut sol)
            .expect("ok");
        let t6 = t.elapsed();
        println!(
            "A {:.2} LU {:.2} W {:.2} solve {:.2} | SteadySolver::new {:.2} first solve {:.2} ms",
            t1.as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            (t3 - t2).as_secs_f64() * 1e3,
            (t4 - t3).as_secs_f64() * 1e3,
            (t5 - t4).as_secs_f64() * 1e3,
            (t6 - t5).as_secs_f64() * 1e3
        );
    }
}
