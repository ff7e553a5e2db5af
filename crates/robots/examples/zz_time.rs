fn main() {
    for name in ["paper", "ipanema1", "cogiro"] {
        let r = cablerobot_robots::Robot::load(std::path::Path::new(&format!("robots/{name}.toml"))).unwrap();
        let t = std::time::Instant::now();
        let mut n = 0;
        cablerobot_robots::scenario::run(&r, true, r.stop, |_| n += 1).unwrap();
        println!("{name}: {:?} per step ({n} steps)", t.elapsed() / n);
    }
}
