use polevault::vault::{ReferenceVault, Vault, VaultParams};
fn main() {
    let p = VaultParams::default();
    let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
    for k in 1..=296 {
        v.advance(k as f64 * 0.001, &mut |_, _| {}).unwrap();
        if k >= 280 {
            let st = v.state();
            let nn = 41;
            let (mut it, mut vt, mut ir, mut vr) = (0, 0.0f64, 0, 0.0f64);
            for i in 0..nn {
                let a = st.v[3 * i].hypot(st.v[3 * i + 1]);
                if a > vt {
                    vt = a;
                    it = i;
                }
                if st.v[3 * i + 2].abs() > vr {
                    vr = st.v[3 * i + 2].abs();
                    ir = i;
                }
            }
            println!("t {:.3} max trans v {vt:.3} at node {it}, max rot v {vr:.3} at node {ir}; tip theta {:.4} Ek pole {:.1} lam {:?}", st.t, st.q[3*40+2], v.energies().kinetic_beams, &st.lam);
        }
    }
}
