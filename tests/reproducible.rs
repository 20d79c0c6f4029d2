//! `--example paper` run twice gives bit-identical CSVs apart from measured wall times and
//! memory (issue 11): the cheap scenes, each run twice into fresh directories, the files compared
//! byte by byte after the measured columns are blanked.
use dualfem::app::figures::SCENES;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Columns that hold measurements of this machine (time, memory), not results.
const MEASURED: [&str; 6] = [
    "wall_ms",
    "evaluate_s",
    "factor_s",
    "solve_s",
    "iteration_s",
    "peak_memory_mb",
];

/// Scenes cheap enough to run twice in a test (each well under a second in release).
const CHEAP: [&str; 15] = [
    "sheet_stretch",
    "balloon",
    "shallow_cap",
    "pmma_cap",
    "creep_life",
    "stiffened_panel",
    "voigt_creep",
    "balloon_modes",
    "disk_transient",
    "gas_balloon",
    "sealed_disk_modes",
    "twin_balloons",
    "annulus_torsion",
    "square_airbag",
    "stiffened_panel_wrinkling",
];

fn fresh_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dualfem-reproducible-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every CSV of `dir` with the measured columns blanked.
fn csvs(dir: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "csv") {
            let text = std::fs::read_to_string(&path).unwrap();
            let mut lines = text.lines();
            let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
            let skip: Vec<bool> = header.iter().map(|h| MEASURED.contains(h)).collect();
            let mut kept = header.join(",");
            for line in lines {
                let cells: Vec<&str> = line
                    .split(',')
                    .zip(&skip)
                    .map(|(c, &s)| if s { "" } else { c })
                    .collect();
                kept.push('\n');
                kept.push_str(&cells.join(","));
            }
            out.insert(
                path.file_name().unwrap().to_string_lossy().into_owned(),
                kept,
            );
        }
    }
    out
}

#[test]
fn cheap_scenes_write_bit_identical_csvs_twice() {
    let (a, b) = (fresh_dir("a"), fresh_dir("b"));
    let mut scenes = 0;
    for (name, scene) in SCENES {
        if !CHEAP.contains(&name) {
            continue;
        }
        scenes += 1;
        scene(&a).unwrap_or_else(|e| panic!("{name}: {e}"));
        scene(&b).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    assert_eq!(scenes, CHEAP.len(), "every cheap scene is in SCENES");
    let (ca, cb) = (csvs(&a), csvs(&b));
    assert!(ca.len() >= CHEAP.len(), "{:?}", ca.keys());
    assert_eq!(ca.keys().collect::<Vec<_>>(), cb.keys().collect::<Vec<_>>());
    for (file, text) in &ca {
        assert!(text == &cb[file], "{file} differs between two runs");
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}
