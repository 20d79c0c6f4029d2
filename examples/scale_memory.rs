//! Where the heap goes at the peak of a scale solve: the issue-9 membrane of `--cells N` cells a
//! side (default 400, 478 k dofs) solved by Newton from the flat start, with every allocation of
//! 1 MB or more recorded with its call stack. At the end it prints the heap's peak and the live
//! large blocks at that moment, grouped by the first frames of this crate (and faer's) that made
//! them. The heap is counted by a wrapper around the system allocator, not by the OS.
//!
//! `cargo run --release --example scale_memory [-- --cells N] [--subdomains auto|one]`
use dualfem::scenes::scale::{build, Params};
use dualfem::solve::linear::{LinearSolver, Ordering, Subdomains};
use dualfem::solve::{newton, Equilibrium, NewtonOptions};
use std::alloc::{GlobalAlloc, Layout, System};
use std::backtrace::Backtrace;
use std::cell::Cell;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering as Atomic};
use std::sync::{Arc, Mutex};

/// Blocks at least this large are recorded with their stack.
const LARGE: usize = 1 << 20;

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// Off while the stacks are resolved (which allocates under the backtrace lock).
static RECORDING: AtomicBool = AtomicBool::new(true);

type Blocks = HashMap<usize, (usize, Arc<Backtrace>)>;
static BLOCKS: Mutex<Option<Blocks>> = Mutex::new(None);
/// The large blocks live at the highest peak seen so far, and that peak.
static AT_PEAK: Mutex<(usize, Vec<(usize, Arc<Backtrace>)>)> = Mutex::new((0, Vec::new()));

thread_local! {
    static INSIDE: Cell<bool> = const { Cell::new(false) };
}

/// Run `f` unless this thread is already inside the recorder (its own allocations).
fn guarded(f: impl FnOnce()) {
    if INSIDE.with(|g| g.replace(true)) {
        return;
    }
    f();
    INSIDE.with(|g| g.set(false));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(p as usize, layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(p as usize, layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        shrank(p as usize, layout.size());
        unsafe { System.dealloc(p, layout) }
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, size) };
        if !q.is_null() {
            shrank(p as usize, layout.size());
            grew(q as usize, size);
        }
        q
    }
}

fn grew(p: usize, size: usize) {
    let live = LIVE.fetch_add(size, Atomic::Relaxed) + size;
    let peak = PEAK.fetch_max(live, Atomic::Relaxed).max(live);
    if (size < LARGE && live < peak) || !RECORDING.load(Atomic::Relaxed) {
        return;
    }
    guarded(|| {
        let mut blocks = BLOCKS.lock().unwrap();
        let blocks = blocks.get_or_insert_with(HashMap::new);
        if size >= LARGE {
            blocks.insert(p, (size, Arc::new(Backtrace::force_capture())));
        }
        let mut at = AT_PEAK.lock().unwrap();
        // a new snapshot once the peak has grown by 8 MB (the small blocks are not listed)
        if live >= peak && live > at.0 + (8 << 20) {
            at.0 = live;
            at.1 = blocks.values().cloned().collect();
        }
    });
}

fn shrank(p: usize, size: usize) {
    LIVE.fetch_sub(size, Atomic::Relaxed);
    if size >= LARGE {
        guarded(|| {
            if let Some(b) = BLOCKS.lock().unwrap().as_mut() {
                b.remove(&p);
            }
        });
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The first frames of a stack inside this crate or faer, outermost last (the allocating
/// function first), three of them.
fn site(bt: &Backtrace) -> String {
    let text = format!("{bt}");
    let frames: Vec<String> = text
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            let name = l.split_once(": ")?.1;
            (name.starts_with("dualfem::") || name.starts_with("faer::"))
                .then(|| name.rsplit_once("::h").map_or(name, |(a, _)| a).to_string())
        })
        .take(3)
        .collect();
    if frames.is_empty() {
        "(outside the crate)".into()
    } else {
        frames.join(" ← ")
    }
}

fn main() {
    let mut cells = 400usize;
    let mut subdomains = Subdomains::Auto;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--cells" => cells = args.next().and_then(|v| v.parse().ok()).unwrap_or(cells),
            "--subdomains" => {
                if args.next().as_deref() == Some("one") {
                    subdomains = Subdomains::One;
                }
            }
            other => {
                eprintln!("unknown argument {other}");
                std::process::exit(2);
            }
        }
    }
    let mb = |b: usize| b as f64 / (1u64 << 20) as f64;
    let (mesh, problem) = build::<f64>(&Params::issue9(), cells).expect("the scale model");
    let built = LIVE.load(Atomic::Relaxed);
    let n = problem.n();
    let mut lin = LinearSolver::with_ordering(Ordering::Auto).with_subdomains(subdomains);
    let rep = newton(
        &problem,
        &mut lin,
        vec![0.0; n],
        1.0,
        &NewtonOptions::for_precision::<f64>(),
    )
    .expect("the scale solve converges");
    drop(rep);
    drop(lin);
    drop((mesh, problem));
    // taken out of the lock: resolving the stacks below allocates, and records
    let at = std::mem::take(&mut *AT_PEAK.lock().unwrap());
    RECORDING.store(false, Atomic::Relaxed);
    let mut groups: HashMap<String, (usize, usize)> = HashMap::new();
    for (size, bt) in &at.1 {
        let g = groups.entry(site(bt)).or_default();
        g.0 += size;
        g.1 += 1;
    }
    let listed: usize = groups.values().map(|g| g.0).sum();
    let mut groups: Vec<_> = groups.into_iter().collect();
    groups.sort_by_key(|g| std::cmp::Reverse(g.1 .0));
    println!(
        "{n} dofs: heap after the build {:.0} MB, peak {:.0} MB (snapshot at {:.0} MB: {:.0} MB in blocks ≥ 1 MB)",
        mb(built),
        mb(PEAK.load(Atomic::Relaxed)),
        mb(at.0),
        mb(listed)
    );
    println!("{:>9} {:>6}  allocated by", "MB", "blocks");
    for (site, (bytes, count)) in groups {
        println!("{:>9.1} {count:>6}  {site}", mb(bytes));
    }
}
