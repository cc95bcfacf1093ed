//! Benchmark scene S1 "spheres-10k" (see /work/shared/bench/README.md and bench/README.md).
//!
//! 10,000 spheres r = 0.005 m, density 2650, in a box of 5 infinite walls; kn = 1e5, ks = 7e4,
//! μ = 0.5, no viscous damping, local damping 0.3, gravity −9.81 z, dt = 1e-5, Verlet distance
//! 0.5 r. Starts from the settled bed `s1_settled_state.txt.gz` (id x y z radius vx vy vz wx wy wz),
//! runs WARMUP untimed steps, then NSTEPS timed steps, and prints a `RESULT {json}` line.
//!
//! Parameters (environment variables, or `KEY=value` command-line arguments, which win):
//! - `NSTEPS` (3000), `WARMUP` (200), `THREADS` (1),
//! - `STATE` (path of the settled state, default /work/shared/bench/data/s1_settled_state.txt.gz),
//! - `REPEAT` (1): run the timed protocol this many times, each from a freshly built scene.
//! - `LAW` (`linear`): `hertz` runs the Hertz–Mindlin variant of the bed (`s1::build_with_law`).
//! - `PERIODIC` (0): 1 runs the same bed in a periodic cell of the box's width and depth (height
//!   1 m, far above the bed) instead of its four side walls; the floor stays (issue 14's benchmark:
//!   the cost of the periodic collider and of the contacts through the faces). Without its side
//!   walls the bed is no longer in equilibrium (the walls carried its lateral thrust, which the
//!   images take up only after it rearranges): settle it first with `SETTLE`.
//! - `SETTLE` (0): untimed steps before the warm-up (both variants, so that they compare). The
//!   periodic bed settled in its cell is `bench/data/s1_periodic_settled_state.txt.gz` (`STATE=`).
//! - `VERLET` (unset: 0.5 r): the collider's Verlet distance in metres; `VERLET=0` refreshes the
//!   boxes at every step (the periodic and the walled refresh compared).
//! - `DUMP` (unset): write the final state of the (last) run to this path, in the format of the
//!   start state (id x y z radius vx vy vz wx wy wz), for comparison with YADE's.
//!
//! CPU time is read from /proc/self/stat (utime + stime of the whole process, all threads, in
//! clock ticks of 1/100 s). With more than one thread, rayon's idle workers spin for a while
//! before sleeping, so CPU time is not a measure of work there: compare wall time for speed-ups.
//!
//! Run: `cargo run --release --example s1_bench -- THREADS=2`

use std::time::Instant;

use sudodem::prelude::*;

#[path = "../benches/common/s1.rs"]
mod s1;
use s1::{build_with_law, read_state, DEFAULT_STATE};
use sudodem::shape::ShapeGeometry;

const R: Real = 0.005;

/// utime + stime of this process (all threads) in seconds, from /proc/self/stat.
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").expect("/proc/self/stat");
    // Fields after the command name (which is in parentheses and may contain spaces).
    let rest = &s[s.rfind(')').unwrap() + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3 (state); utime is field 14, stime field 15.
    let utime: f64 = f[14 - 3].parse().unwrap();
    let stime: f64 = f[15 - 3].parse().unwrap();
    const CLK_TCK: f64 = 100.0; // sysconf(_SC_CLK_TCK) is 100 on Linux/x86-64 and aarch64.
    (utime + stime) / CLK_TCK
}

struct Stats {
    pp: usize,
    pw: usize,
    potential: usize,
    vmax: Real,
    vmax_id: usize,
    v99: Real,
    n_above_1mm_s: usize,
    vmean: Real,
    z_top_99: Real,
    unbalanced: Real,
    collider_updates: u64,
}

fn stats(s: &Scene<D3>) -> Stats {
    let (mut pp, mut pw) = (0, 0);
    for i in s.interactions.list.iter().filter(|i| i.is_real()) {
        let k1 = s.bodies[i.id1 as usize].shape.kind();
        let k2 = s.bodies[i.id2 as usize].shape.kind();
        if k1 == ShapeKind::Sphere && k2 == ShapeKind::Sphere {
            pp += 1;
        } else {
            pw += 1;
        }
    }
    let sph: Vec<_> = s.bodies.iter().filter(|b| b.shape.kind() == ShapeKind::Sphere).collect();
    let vs: Vec<Real> = sph.iter().map(|b| b.state.vel.norm()).collect();
    let (imax, vmax) = vs.iter().enumerate().fold((0, 0.0), |acc, (i, &v)| if v > acc.1 { (i, v) } else { acc });
    let mut vsorted = vs.clone();
    vsorted.sort_by(|a, b| a.total_cmp(b));
    let mut zs: Vec<Real> = sph.iter().map(|b| b.state.pos.z).collect();
    zs.sort_by(|a, b| a.total_cmp(b));
    let collider_updates = s
        .engines
        .iter()
        .find_map(|e| match &e.engine {
            Engine::Collider(c) => Some(c.num_updates),
            _ => None,
        })
        .unwrap_or(0);
    Stats {
        pp,
        pw,
        potential: s.interactions.len(),
        vmax,
        // Id in the state file (bodies 0..5 are the walls).
        vmax_id: sph[imax].id - 5,
        v99: vsorted[(0.99 * vsorted.len() as Real) as usize],
        n_above_1mm_s: vs.iter().filter(|&&v| v > 1e-3).count(),
        vmean: vs.iter().sum::<Real>() / vs.len() as Real,
        z_top_99: zs[(0.99 * zs.len() as Real) as usize] + R,
        unbalanced: s.unbalanced_force(&Vec3::new(0.0, 0.0, -9.81)),
        collider_updates,
    }
}

fn stats_json(st: &Stats) -> String {
    format!(
        "{{\"contacts_pp\": {}, \"contacts_pw\": {}, \"contacts_total\": {}, \"n_interactions_incl_virtual\": {}, \
         \"vmax\": {:e}, \"vmax_id\": {}, \"v99\": {:e}, \"n_above_1mm_s\": {}, \"vmean\": {:e}, \"z_top_99pct\": {}, \"unbalanced\": {:e}, \"collider_updates\": {}}}",
        st.pp,
        st.pw,
        st.pp + st.pw,
        st.potential,
        st.vmax,
        st.vmax_id,
        st.v99,
        st.n_above_1mm_s,
        st.vmean,
        st.z_top_99,
        st.unbalanced,
        st.collider_updates
    )
}

fn param(name: &str, default: &str) -> String {
    let prefix = format!("{name}=");
    std::env::args()
        .skip(1)
        .find_map(|a| a.strip_prefix(&prefix).map(str::to_string))
        .or_else(|| std::env::var(name).ok())
        .unwrap_or_else(|| default.to_string())
}

fn main() {
    let nsteps: u64 = param("NSTEPS", "3000").parse().expect("NSTEPS");
    let warmup: u64 = param("WARMUP", "200").parse().expect("WARMUP");
    let threads: usize = param("THREADS", "1").parse().expect("THREADS");
    let repeat: usize = param("REPEAT", "1").parse().expect("REPEAT");
    let path = param("STATE", DEFAULT_STATE);
    let law = param("LAW", "linear");
    let periodic = param("PERIODIC", "0") == "1";
    let settle: u64 = param("SETTLE", "0").parse().expect("SETTLE");
    assert!(law == "linear" || law == "hertz", "LAW must be linear or hertz, got {law}");
    sudodem::parallel::set_num_threads(threads).expect("thread count");
    let rows = read_state(&path);
    let n = rows.len();
    for _ in 0..repeat {
        let mut s = build_with_law(&rows, law == "hertz");
        if periodic {
            for id in 1..5 {
                s.erase_body(sudodem::body::BodyId(id)).unwrap(); // the side walls
            }
            s.periodic = true;
            s.cell.set_box(&[s1::L, s1::L, 1.0]).unwrap();
        }
        if let Ok(v) = param("VERLET", "").parse::<Real>() {
            // the collider's Verlet distance (absolute; 0: the boxes are refreshed every step,
            // which measures the cost of a refresh)
            for e in s.engines.iter_mut() {
                if let Engine::Collider(c) = &mut e.engine {
                    c.verlet_dist = v;
                }
            }
        }
        s.run(settle).unwrap();
        let t_w = Instant::now();
        s.run(warmup).unwrap();
        let warm_s = t_w.elapsed().as_secs_f64();
        let st0 = stats(&s);
        let (c0, t0) = (cpu_seconds(), Instant::now());
        s.run(nsteps).unwrap();
        let (wall, c1) = (t0.elapsed().as_secs_f64(), cpu_seconds());
        let cpu = c1 - c0;
        let st1 = stats(&s);
        let cavg = 0.5 * ((st0.pp + st0.pw) + (st1.pp + st1.pw)) as f64;
        let denom = (n as f64) * (nsteps as f64);
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        let load: Vec<&str> = load.split_whitespace().take(3).collect();
        println!(
            "RESULT {{\"scene\": \"S1\", \"code\": \"sudodem-rs\", \"law\": \"{}\", \"periodic\": {}, \"threads\": {}, \"nsteps\": {}, \"warmup\": {}, \
             \"n_particles\": {}, \"wall_s\": {:.4}, \"cpu_s\": {:.2}, \"us_per_particle_step\": {:.4}, \
             \"us_per_particle_step_cpu\": {:.4}, \"us_per_contact_step\": {:.4}, \"contacts_avg\": {}, \
             \"warmup_wall_s\": {:.3}, \"start\": {}, \"end\": {}, \"loadavg\": [{}]}}",
            law,
            periodic,
            sudodem::parallel::num_threads(),
            nsteps,
            warmup,
            n,
            wall,
            cpu,
            1e6 * wall / denom,
            1e6 * cpu / denom,
            1e6 * wall / (cavg * nsteps as f64),
            cavg,
            warm_s,
            stats_json(&st0),
            stats_json(&st1),
            load.join(", ")
        );
        let dump = param("DUMP", "");
        if !dump.is_empty() {
            write_state(&s, &dump);
        }
    }
}

fn write_state(s: &Scene<D3>, path: &str) {
    use std::fmt::Write as _;
    let mut out = format!(
        "# sudodem S1 state at iter={} time={} dt={}\n# id x y z radius vx vy vz wx wy wz\n",
        s.iter, s.time, s.dt
    );
    for b in s.bodies.iter().filter(|b| b.shape.kind() == ShapeKind::Sphere) {
        let (p, v, w) = (&b.state.pos, &b.state.vel, &b.state.ang_vel);
        writeln!(
            out,
            "{} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e}",
            b.id - 5,
            p.x,
            p.y,
            p.z,
            b.shape.equivalent_radius().unwrap_or(0.0),
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        )
        .unwrap();
    }
    std::fs::write(path, out).unwrap_or_else(|e| panic!("cannot write {path}: {e}"));
}
