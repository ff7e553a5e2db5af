//! The `CableRobotDrives` FMU: the core library's four motor drives (armature circuit, PI current loop, voltage
//! and current limits) adapted to [`fmi_export::Model`] in [`drives`], and exported as the 34 FMI 2.0
//! co-simulation functions. It goes between the controller's torque commands and the plant's torque inputs.
//!
//! The crate is the FMU's binary (`cdylib`) and a library for its own tests and its `describe` example, which
//! prints the FMU's modelDescription.xml and documentation for the packaging tool.
#![allow(non_snake_case)]

pub mod drives;

pub use drives::DrivesFmu;

/// The robot whose drives this loaded binary is, when its FMU carries a robot file (none: the paper's).
pub static ROBOT: cablerobot_fmu_common::robot::RobotSlot = cablerobot_fmu_common::robot::RobotSlot::new();
cablerobot_fmu_common::release_robot_at_unload!(ROBOT);

fmi_export::export_fmu!(DrivesFmu);
fmi_export::export_fmu3!(DrivesFmu);

/// The FMU's `documentation/index.html` beyond its variables: what it is and how to connect it.
pub const ABOUT_HTML: &str = r#"<p>Four motor drives for the FMUs of the <code>cablerobot</code> project (M. A. Khosravi and H. D. Taghirad,
<em>Robust PID Control of Cable-Driven Robots with Elastic Cables</em>), whose plant takes the motor torque as ideal: each a DC motor's armature circuit
(L di/dt = V &minus; R i &minus; k<sub>e</sub> &omega;) under a PI current loop tuned from its bandwidth
(K<sub>p</sub> = L &omega;<sub>c</sub>, K<sub>i</sub> = R &omega;<sub>c</sub>), with the current command i* = u_cmd / k<sub>t</sub>
clipped at Imax and the voltage at Vmax. It delivers the torque k<sub>t</sub> i.</p>
<p>Connect the controller's <code>u[i]</code> to <code>u_cmd[i]</code>, this FMU's <code>u[i]</code> to the plant's <code>u[i]</code>,
and the plant's <code>qdot[i]</code> to <code>qdot[i]</code> (the back-EMF). All quantities are on the cable side of the gear.</p>
<p>Defaults: a 24 V, 150 W brushed DC motor behind a 100:1 gearhead on a 5 A servo amplifier with a 1 kHz current loop
(k<sub>t</sub> = 3.02 N.m/A, R = 0.299 &Omega;, L = 0.082 mH), which delivers the paper run's largest torque (6.56 N.m) with
2.3 times margin in current and 37 % in voltage at its fastest motor speed (4.84 rad/s). With <code>steady_start</code>
the drives start holding their first command, as a robot holds its start pose before a run.</p>"#;
