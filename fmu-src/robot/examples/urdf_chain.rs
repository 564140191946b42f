//! `cargo run -p robot --example urdf_chain -- FILE.urdf [TIP]`: the chain the reader extracts
//! (joints, lumped links), or the refusal.

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: urdf_chain FILE.urdf [TIP]");
        return std::process::ExitCode::from(2);
    };
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    match robot::parse_chain(&text, args.get(1).map(String::as_str)) {
        Ok(c) => {
            println!(
                "{}: {} → {}, {} joints",
                c.robot_name,
                c.root,
                c.tip,
                c.joints.len()
            );
            for (j, (l, lumped)) in c.joints.iter().zip(c.links.iter().zip(&c.lumped)) {
                println!(
                    "  {:<28} p = [{:+.4} {:+.4} {:+.4}]  m = {:.4} kg  lumped {:?}",
                    j.name, j.translation.x, j.translation.y, j.translation.z, l.mass, lumped
                );
            }
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {path}: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
