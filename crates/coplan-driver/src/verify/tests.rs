use super::*;

#[test]
#[ignore = "diagnostic"]
fn chain_profile() {
    let json = std::fs::read_to_string("/tmp/o2/transport_aus_kiste.json").unwrap();
    let program = read_program_json(&json).unwrap();
    let replay = Replay::new(&program, &CellSearchPath::new()).unwrap();
    for (k, s) in program_samples(&program).iter().enumerate() {
        let (d, r) = replay.chain_error(&s.positions_rad);
        if k % 25 == 0 || d > 5e-5 {
            println!("{:.3} {:.4} mm {:.4} deg", s.time_s, d * 1e3, r.to_degrees());
        }
    }
}
