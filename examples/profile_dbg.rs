use polevault::vault::{ReferenceVault, Vault, VaultParams};
fn main() {
    let v = Vault::new(VaultParams::default(), ReferenceVault::builtin()).unwrap();
    let p = v.pole_profile().unwrap();
    println!("s_max {} v_max {} v_tip {} coef {:?} p(L) {}", p.s_max, p.v_max, p.v_tip, p.coef, p.speed(4.2));
    println!("{:?}", p.presim_speed.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>());
}
