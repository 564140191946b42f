//! `trajectory-fmu-describe --out DIR [--resources DIR]`: writes JointTrajectory's modelDescription.xml and
//! documentation/index.html into DIR, from the variables table (what `harness pack` packs).

fn main() -> std::process::ExitCode {
    fmi2::doc::describe_main::<trajectory_fmu::JointTrajectory>()
}
