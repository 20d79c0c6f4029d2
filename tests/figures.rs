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

/// The atlas's figures (written by `--example atlas`, a minute of runs) drawn again from their
/// committed CSVs alone: the stability atlas from `stability_atlas.csv` (its legend the
/// outcomes the rows hold) and each work–precision chart from `work_precision_<scene>.csv`
/// through the figure rule of `report::write_figure`.
#[test]
fn the_atlas_figures_are_drawn_from_their_committed_csvs() {
    use dualfem::app::figures::atlas::{draw_atlas, draw_work_precision};
    use dualfem::report::Table;
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
    let out = std::env::temp_dir().join(format!("dualfem-atlas-figures-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let atlas = Table::read_csv(&figures.join("stability_atlas.csv")).unwrap();
    assert!(atlas.rows.len() > 20, "{} atlas rows", atlas.rows.len());
    draw_atlas(&out, &atlas).unwrap();
    let mut drawn = 0;
    for stem in files(&figures, "csv") {
        let Some(scene) = stem.strip_prefix("work_precision_") else {
            continue;
        };
        if scene == "cheapest" {
            continue;
        }
        let own = Table::read_csv(&figures.join(format!("{stem}.csv"))).unwrap();
        draw_work_precision(&out, &own).unwrap_or_else(|e| panic!("{stem}: {e}"));
        assert!(out.join(format!("{stem}.png")).exists(), "{stem}.png");
        drawn += 1;
    }
    // one chart per scene of the study, each with its own PNG committed beside its CSV
    assert_eq!(
        drawn,
        files(&figures, "png")
            .iter()
            .filter(|p| p.starts_with("work_precision_"))
            .count()
    );
    assert!(
        drawn >= 15,
        "{drawn} work–precision charts (15 scenes in the study)"
    );
    std::fs::remove_dir_all(&out).ok();
}
