//! Every figure is its CSV drawn (issue 18, item 1): every scene of `--example paper` is run into
//! a fresh directory, and writing a PNG whose legend names a series that is not a group of the
//! CSVs it is drawn from is an error (`report::write_figure`), so each scene must succeed; and
//! every PNG it writes has a CSV of the same name or of its scene beside it.
use dualfem::app::figures::SCENES;
use rayon::prelude::*;
use std::path::Path;

fn files(dir: &Path, ext: &str) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == ext).then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    v.sort();
    v
}

#[test]
fn every_legend_series_of_every_figure_is_a_group_of_its_csv() {
    let root = std::env::temp_dir().join(format!("dualfem-figures-{}", std::process::id()));
    let failures: Vec<String> = SCENES
        .par_iter()
        .filter_map(|(name, scene)| {
            // one directory per scene, so that each PNG can be matched with its scene's CSVs
            let dir = root.join(name);
            std::fs::create_dir_all(&dir).unwrap();
            let result = scene(&dir).map_err(|e| format!("{name}: {e}"));
            if let Err(e) = result {
                return Some(e);
            }
            let csvs = files(&dir, "csv");
            let pngs = files(&dir, "png");
            if pngs.is_empty() {
                return Some(format!("{name}: no PNG"));
            }
            pngs.iter()
                .find(|png| !csvs.iter().any(|c| c == *png || c == name))
                .map(|png| format!("{name}: {png}.png has no CSV of its name or its scene's"))
        })
        .collect();
    let _ = std::fs::remove_dir_all(&root);
    assert!(failures.is_empty(), "{failures:#?}");
}
