//! Helpers shared by the core's tests, which run both natively and as WebAssembly in a
//! headless browser (`wasm-pack test`), the way glam does it.

/// Path to `../shared` (the reference data beside the project), or `None` with a message
/// when it is absent (a user's fresh clone) or when running as WebAssembly (no file system).
#[allow(dead_code)]
pub fn shared_dir() -> Option<std::path::PathBuf> {
    if cfg!(target_family = "wasm") {
        return None;
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: ../shared (reference data) is absent");
        None
    }
}

/// The shipped character, database and policy, built into the test binary so that tests
/// using it run as WebAssembly too.
#[allow(dead_code)]
pub fn default_character() -> std::sync::Arc<crate::sim::character::Character> {
    let glb = include_bytes!("../../../public/models/character.glb");
    let db_json = include_str!("../../../public/motion/default-db.json");
    let policy_json = include_str!("../../../public/policies/default-policy.json");
    let db = crate::motion::database::MotionDb::load(db_json, glb).expect("default database loads");
    let policy =
        crate::policy::lookup::PolicyLookup::from_json(policy_json, &db).expect("default policy loads");
    std::sync::Arc::new(crate::sim::character::Character::new(db, policy).expect("character"))
}

/// Assert two floats are within `eps`, printing both and the difference.
#[macro_export]
macro_rules! assert_approx {
    ($a:expr, $b:expr, $eps:expr) => {{
        let (a, b, eps): (f64, f64, f64) = ($a as f64, $b as f64, $eps as f64);
        assert!(
            (a - b).abs() <= eps,
            "assert_approx failed: {} = {a}, {} = {b}, |diff| = {} > {eps}",
            stringify!($a),
            stringify!($b),
            (a - b).abs()
        );
    }};
}

/// `text` (a JSON document) with its value edited by `edit`: for tests of what a reader refuses.
pub fn edited_json(text: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    edit(&mut v);
    v.to_string()
}

/// A goal at (10, 0) walled in on all four sides by boxes (a route or field finds no way in).
#[allow(dead_code)]
pub fn walled_in_goal() -> (Vec<crate::geometry::Shape>, glam::DVec2) {
    use glam::DVec2;
    let ring = (0..4)
        .map(|k| {
            let a = k as f64 * std::f64::consts::FRAC_PI_2;
            let c = DVec2::new(10.0 + libm::cos(a), libm::sin(a));
            crate::geometry::Shape::oriented_box(c, DVec2::new(0.4, 2.4), k as f64 * 90.0)
        })
        .collect();
    (ring, DVec2::new(10.0, 0.0))
}

/// FNV-1a over the bits of every agent's trajectory: a crowd walk's fingerprint, the same
/// natively and as WebAssembly when the walk is.
#[allow(dead_code)]
pub fn trajectory_hash(w: &crate::sim::world::World) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for a in w.agents() {
        for v in a.trajectory.iter().flatten() {
            for byte in v.to_bits().to_le_bytes() {
                hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    hash
}

/// A circle swap scene of `n` agents on a circle of `radius` m, each walking to the opposite
/// point (the main agent at angle 0).
#[allow(dead_code)]
pub fn circle_swap(n: usize, radius: f64) -> String {
    let place = |k: usize| {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        let (s, c) = libm::sincos(a);
        (
            [radius * c, radius * s],
            a.to_degrees() + 180.0,
            [-radius * c, -radius * s],
        )
    };
    let agents: Vec<String> = (1..n)
        .map(|k| {
            let (p, h, g) = place(k);
            format!(
                r#"{{"position":[{},{}],"heading_deg":{h},"goal":[{},{}]}}"#,
                p[0], p[1], g[0], g[1]
            )
        })
        .collect();
    let (p, h, g) = place(0);
    format!(
        r#"{{"version":1,"agent":{{"position":[{},{}],"heading_deg":{h}}},"goal":[{},{}],"agents":[{}]}}"#,
        p[0],
        p[1],
        g[0],
        g[1],
        agents.join(",")
    )
}
