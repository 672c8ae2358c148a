use airattack_sim::coupler::World;
use airattack_sim::exchange::wind_10m_above_ground;
use airattack_sim::scenario::coupled::FireWindMode;
use airattack_sim::scenario::Scenario;
use airattack_sim::validation::coupled::{cruz_line_fire_scenario, head_x_m};

#[test]
fn diag() {
    let mode = match std::env::var("MODE").as_deref() {
        Ok("resolved") => FireWindMode::Resolved,
        _ => FireWindMode::Averaged,
    };
    let text = cruz_line_fire_scenario(20.0, Some(mode));
    let s = Scenario::from_toml(&text, "x").unwrap();
    let mut w = World::new(&s, "x").unwrap();
    let mut next = 50.0;
    while w.t_s() < 950.0 {
        w.tick().unwrap();
        if w.t_s() >= next - 1e-9 {
            next += 50.0;
            let hx = head_x_m(&w, w.t_s());
            let d = w.fire.fuel.dims;
            let j = d.ny / 2;
            let ih = (hx / 20.0) as isize;
            let a = w.air.as_ref().unwrap();
            let mut line = format!("t {:5.0} head {:5.0} | fire-u:", w.t_s(), hx);
            for di in -6..=6isize {
                let i = (ih + di).max(0) as usize;
                line += &format!(" {:5.1}", w.fire.wind_u10_mps[d.idx(i, j)]);
            }
            line += " | res-u:";
            for di in -6..=6isize {
                let i = (ih + di).max(0) as usize;
                if i >= a.window.i0 && i < a.window.i0 + a.window.nx {
                    let (u, _) = wind_10m_above_ground(a, i - a.window.i0, j - a.window.j0);
                    line += &format!(" {:5.1}", u);
                }
            }
            let burning = (0..d.nx)
                .filter(|&i| w.fire.state.state(d.idx(i, j)) == airattack_fire::CellState::Burning)
                .count();
            line += &format!(" | burning in row {burning}");
            eprintln!("{line}");
            if w.t_s() > 600.0 && w.t_s() < 1000.0 {
                for jj in (j - 6..=j + 6).rev() {
                    let mut r = String::from("   ");
                    for di in -8..=4isize {
                        let i = (ih + di).max(0) as usize;
                        let k = d.idx(i, jj);
                        let c = match w.fire.state.state(k) {
                            airattack_fire::CellState::Burning => 'B',
                            airattack_fire::CellState::BurntOut => '.',
                            _ => 'o',
                        };
                        r += &format!(
                            " {c}{:+4.1}/{:+4.1}",
                            w.fire.wind_u10_mps[k], w.fire.wind_v10_mps[k]
                        );
                    }
                    eprintln!("{r}");
                }
            }
        }
    }
}
