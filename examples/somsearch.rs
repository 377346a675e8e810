//! Trace the SOM failure preset.
use shoal::*;
fn main() {
    let s = preset("som-failure").unwrap();
    let mut w = World::new(s).unwrap();
    let mut st = Stepper::new();
    for t in 0..120 {
        st.step(&mut w);
        if t % 5 == 0 {
            println!(
                "{t}: {:?}",
                w.positions
                    .iter()
                    .map(|p| ((p.x * 100.0).round() / 100.0, (p.y * 100.0).round() / 100.0))
                    .collect::<Vec<_>>()
            );
        }
    }
}
