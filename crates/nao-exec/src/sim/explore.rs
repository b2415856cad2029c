use super::kinematics::*;

fn paper(d: f64, theta: f64) -> bool {
    if !(15.0..=23.0).contains(&d) || theta > 0.0 { return false; }
    let min = if d <= 20.0 { -25.0 + (d - 15.0) / 5.0 * 13.0 } else { -12.0 + (d - 20.0) / 3.0 * 8.0 };
    theta >= min
}

fn grid(sign: f64, z: f64, offset: f64, approach_of: &dyn Fn(f64) -> Approach, print: bool) -> f64 {
    let settings = IkSettings::default();
    let mut inter = 0; let mut uni = 0;
    for theta in (-40..=10).rev().step_by(5) {
        let mut line = format!("{theta:>4} ");
        for d in 10..=28 {
            let x = d as f64 * 10.0 + offset;
            let t = (sign * theta as f64).to_radians();
            let target = [x, x * t.tan(), z];
            let ok = solve_ik(target, approach_of(t), &settings).reached;
            let want = paper(d as f64, theta as f64);
            if ok || want { uni += 1; } if ok && want { inter += 1; }
            line.push(match (ok, want) { (true, true) => '#', (true, false) => '+', (false, true) => 'o', _ => '.' });
        }
        if print { println!("{line}"); }
    }
    inter as f64 / uni.max(1) as f64
}

#[test]
fn explore() {
    let mut best: Vec<(f64, String)> = Vec::new();
    for sign in [1.0f64, -1.0] {
        for z in [40.0f64, 70.0, 88.0, 110.0] {
            for offset in (-60..=0).step_by(10) {
                let offset = offset as f64;
                let s = grid(sign, z, offset, &|_| Approach::Free, false);
                best.push((s, format!("free sign={sign} z={z} off={offset}")));
                for tol in [20.0f64, 30.0, 40.0, 50.0, 60.0] {
                    for bias in [-30.0f64, -15.0, 0.0, 15.0, 30.0] {
                        let s = grid(sign, z, offset, &|t| {
                            let yaw = t + bias.to_radians();
                            Approach::Along { direction: [yaw.cos(), yaw.sin(), 0.0], tolerance: tol.to_radians() }
                        }, false);
                        best.push((s, format!("los sign={sign} z={z} off={offset} tol={tol} bias={bias}")));
                        let s = grid(sign, z, offset, &|_| {
                            let yaw = bias.to_radians();
                            Approach::Along { direction: [yaw.cos(), yaw.sin(), 0.0], tolerance: tol.to_radians() }
                        }, false);
                        best.push((s, format!("fixed sign={sign} z={z} off={offset} tol={tol} yaw={bias}")));
                    }
                }
            }
        }
    }
    best.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (s, l) in best.iter().take(12) { println!("{s:.3} {l}"); }
}
