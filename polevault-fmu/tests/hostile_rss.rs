//! 10,000 instantiate/free cycles leave the resident memory where it was (growth under 1 MB). Alone
//! in its test binary so that no other test's allocations move the figure.

#[path = "hostile/harness.rs"]
mod harness;
use harness::*;

use std::ptr::null_mut;

/// Resident set size in bytes (/proc/self/statm, second field, in pages).
fn rss() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = s.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

/// One life: instantiate, set up, initialize (every 100th: build the vault and step), take, serialize and
/// free an FMU state, free the instance.
fn cycle(k: usize) {
    let f = Fmu::try_new("cycle", k.is_multiple_of(2)).expect("instantiate");
    f.init_at_no_vault_rss();
    let mut s = f.get_state();
    let b = f.serialize(s);
    let (st, mut s2) = f.deserialize(&b);
    assert_eq!(st, Status::Ok);
    if k.is_multiple_of(100) {
        assert_eq!(f.exit(), Status::Ok);
        assert_eq!(f.step(0.0, 0.01), Status::Ok);
    }
    // SAFETY: live component and its handles.
    unsafe {
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), Status::Ok);
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s2), Status::Ok);
        let mut leaked: fmi2FMUstate = null_mut();
        // A state the host never frees: fmi2FreeInstance frees it.
        assert_eq!(fmi2GetFMUstate(f.c, &mut leaked), Status::Ok);
    }
}

trait InitNoVault {
    fn init_at_no_vault_rss(&self);
}

impl InitNoVault for Fmu {
    fn init_at_no_vault_rss(&self) {
        assert_eq!(self.setup(0.0), Status::Ok);
        assert_eq!(self.enter(), Status::Ok);
    }
}

#[cfg(all(target_os = "linux", not(miri)))]
#[test]
fn ten_thousand_instantiate_free_cycles_keep_the_resident_memory() {
    let cycles = std::env::var("HOSTILE_CYCLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000usize);
    // Warm-up: the allocator's arenas, thread-locals and lazily initialised statics reach their size.
    for k in 0..500 {
        cycle(k);
    }
    let before = rss();
    let t0 = std::time::Instant::now();
    for k in 0..cycles {
        cycle(k);
    }
    let after = rss();
    let growth = after as i64 - before as i64;
    println!(
        "{cycles} instantiate/free cycles in {:.1} s: RSS {} kB -> {} kB, growth {} kB",
        t0.elapsed().as_secs_f64(),
        before / 1024,
        after / 1024,
        growth / 1024
    );
    assert!(
        growth < 1 << 20,
        "RSS grew by {growth} bytes over {cycles} cycles"
    );
}
