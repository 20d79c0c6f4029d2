//! A figure is its CSV drawn (issue 18, item 1): [`write_figure`] refuses to draw a series with a
//! legend entry that is not a group of the figure's tables — rows that carry the values the
//! series names (its [`Series::group`], or else its label): text values of their columns
//! (`model`, `branch`, `method`, `source`, …), the name of a column they have a number in
//! (`pressure_exact`: a wide table's series), or `column=value` (`pressure_psi=1130`) — so a
//! curve cannot be plotted without being written, and every reference drawn is a row that names
//! its source. Series without a label (annotations: a marked point, a frame line) carry no
//! legend entry and are not checked; a reading aid with a legend entry ([`Series::level`],
//! [`Series::bound`]: ω² = 0, a target error) needs no group but must be a horizontal or
//! vertical line, so no result can pass for one.
use super::{Cell, Chart, ReportError, Series, Table};
use std::path::Path;

/// The text values a series names: its [`Series::group`], else its label.
fn named_group(s: &Series) -> Vec<&str> {
    if s.group.is_empty() {
        vec![s.label.as_str()]
    } else {
        s.group.iter().map(String::as_str).collect()
    }
}

/// Whether a cell holds `value` (a number compared as a number).
fn cell_is(cell: Option<&Cell>, value: &str) -> bool {
    match cell {
        Some(Cell::Text(s)) => s == value,
        Some(Cell::Num(x)) => value.parse::<f64>().is_ok_and(|v| v == *x),
        Some(Cell::Int(i)) => value.parse::<i64>().is_ok_and(|v| v == *i),
        None => false,
    }
}

/// Whether some row of `tables` carries every value of `group`: as a text cell; for a column
/// name, as a number in that column (a wide table's series is one of its columns); for
/// `column=value`, as that value in that column (`pressure_psi=1130`).
fn is_group(group: &[&str], tables: &[&Table]) -> bool {
    tables.iter().any(|t| {
        let has = |row: &[Cell], v: &str| {
            // `column=value` where `column` is one of the table's (a label may hold a '=')
            if let Some((i, value)) = v
                .split_once('=')
                .and_then(|(c, value)| Some((t.column(c)?, value)))
            {
                return cell_is(row.get(i), value);
            }
            row.iter().any(|c| matches!(c, Cell::Text(s) if s == v))
                || t.column(v)
                    .is_some_and(|i| matches!(row.get(i), Some(Cell::Num(_) | Cell::Int(_))))
        };
        t.rows.iter().any(|row| group.iter().all(|v| has(row, v)))
    })
}

/// Whether a series is a reading aid: flagged as one, and a horizontal or vertical line.
fn is_guide(s: &Series) -> bool {
    let same = |f: fn(&(f64, f64)) -> f64| s.points.windows(2).all(|w| f(&w[0]) == f(&w[1]));
    s.guide && (same(|p| p.0) || same(|p| p.1))
}

/// The legend labels of `charts` whose series name no group of `tables` (and are no reading
/// aid), in drawing order.
pub fn legend_series_not_in(charts: &[Chart], tables: &[&Table]) -> Vec<String> {
    charts
        .iter()
        .flat_map(|c| &c.series)
        .filter(|s| !s.label.is_empty() && !is_guide(s) && !is_group(&named_group(s), tables))
        .map(|s| s.label.clone())
        .collect()
}

/// Write `charts` as one PNG (`columns` panels per row, as
/// [`write_png_grid`](super::write_png_grid)) after checking that every series in a legend is a
/// group of `tables` (the CSVs the figure is drawn from); [`ReportError::NotInCsv`] names those
/// that are not, and nothing is drawn.
pub fn write_figure(
    png: &Path,
    charts: &[Chart],
    columns: usize,
    tables: &[&Table],
) -> Result<(), ReportError> {
    let labels = legend_series_not_in(charts, tables);
    if !labels.is_empty() {
        return Err(ReportError::NotInCsv {
            figure: png.display().to_string(),
            labels,
        });
    }
    super::write_png_grid(png, charts, columns)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{Cell, Style};

    fn table() -> Table {
        let mut t = Table::new(&["model", "x", "y"]);
        t.push(vec![Cell::from("fe"), 0.0.into(), 1.0.into()])
            .unwrap();
        t.push(vec![Cell::from("exact"), 0.0.into(), 1.0.into()])
            .unwrap();
        t
    }

    #[test]
    fn a_legend_series_that_is_not_a_group_of_the_csv_is_refused_and_nothing_is_drawn() {
        let t = table();
        let dir = std::env::temp_dir().join(format!("dualfem-figure-{}", std::process::id()));
        let png = dir.join("f.png");
        let chart = |label: &str| {
            Chart::with_series(
                "t",
                "x",
                "y",
                vec![Series::new(label, vec![(0.0, 1.0)], Style::Line)],
            )
        };
        let err = write_figure(&png, &[chart("fe"), chart("invented")], 2, &[&t]).unwrap_err();
        assert!(
            matches!(&err, ReportError::NotInCsv { labels, .. } if labels == &["invented"]),
            "{err}"
        );
        assert!(!png.exists());
        // a column of numbers is a group (a wide table's series); with a text value, of its rows
        let column = |g: &[&str]| {
            let s = Series::new("c", vec![(0.0, 1.0)], Style::Line).of_groups(g.to_vec());
            Chart::with_series("t", "x", "y", vec![s])
        };
        assert!(legend_series_not_in(&[column(&["y"]), column(&["fe", "y"])], &[&t]).is_empty());
        assert!(!legend_series_not_in(&[column(&["model"])], &[&t]).is_empty());
        // a column's value, numbers compared as numbers
        assert!(
            legend_series_not_in(&[column(&["fe", "y=1"]), column(&["x=0"])], &[&t]).is_empty()
        );
        assert!(!legend_series_not_in(&[column(&["fe", "y=2"])], &[&t]).is_empty());
        let mut eq = t.clone();
        eq.push(vec![Cell::from("p = 1"), 0.0.into(), 1.0.into()])
            .unwrap();
        assert!(legend_series_not_in(&[column(&["p = 1"])], &[&eq]).is_empty());
        // values that no single row carries together are no group
        let apart = Chart::with_series(
            "t",
            "x",
            "y",
            vec![Series::new("mixed", vec![(0.0, 1.0)], Style::Line).of_groups(["fe", "exact"])],
        );
        assert!(write_figure(&png, &[apart], 1, &[&t]).is_err());
        // a reading aid must be a level or a bound, not a curve
        let mut bent = Series::level("zero", 0.0, (0.0, 1.0));
        bent.points.push((2.0, 1.0));
        let guides = |s: Series| Chart::with_series("t", "x", "y", vec![s]);
        assert!(write_figure(&png, &[guides(bent)], 1, &[&t]).is_err());
        write_figure(
            &png,
            &[guides(Series::bound("p_max", 1.0, (0.0, 2.0)))],
            1,
            &[&t],
        )
        .unwrap();
        // a descriptive label that names its group, and an unlabelled annotation, are drawn
        let named = Chart::with_series(
            "t",
            "x",
            "y",
            vec![
                Series::new("FE, 4 elements", vec![(0.0, 1.0)], Style::Line).of_group("fe"),
                Series::new("", vec![(0.5, 1.0)], Style::Markers),
            ],
        );
        write_figure(&png, &[named, chart("exact")], 2, &[&t]).unwrap();
        assert!(png.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
