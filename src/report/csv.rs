//! Minimal CSV writer (and reader, for redrawing a figure from its committed CSV) for result
//! tables.

use super::{ensure_parent, ReportError};
use std::io::Write;
use std::path::Path;

/// One table cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Text(String),
    Num(f64),
    Int(i64),
}

impl From<&str> for Cell {
    fn from(s: &str) -> Self {
        Cell::Text(s.to_string())
    }
}
impl From<String> for Cell {
    fn from(s: String) -> Self {
        Cell::Text(s)
    }
}
impl From<f64> for Cell {
    fn from(x: f64) -> Self {
        Cell::Num(x)
    }
}
impl From<f32> for Cell {
    /// Converted through its shortest decimal representation, so `0.1f32`
    /// is written as `0.1` and not `0.10000000149011612`.
    fn from(x: f32) -> Self {
        Cell::Num(x.to_string().parse::<f64>().unwrap_or(x as f64))
    }
}
impl From<usize> for Cell {
    /// Values above `i64::MAX` (never seen in practice) are kept losslessly as text.
    fn from(x: usize) -> Self {
        match i64::try_from(x) {
            Ok(i) => Cell::Int(i),
            Err(_) => Cell::Text(x.to_string()),
        }
    }
}
impl From<i64> for Cell {
    fn from(x: i64) -> Self {
        Cell::Int(x)
    }
}

/// A table: a header and rows of cells (every row as long as the header).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// Empty table with the given column names.
    pub fn new(header: &[&str]) -> Self {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Append a row; its length must equal the header length.
    pub fn push(&mut self, row: Vec<Cell>) -> Result<(), ReportError> {
        if row.len() != self.header.len() {
            return Err(ReportError::RowLength {
                expected: self.header.len(),
                got: row.len(),
            });
        }
        self.rows.push(row);
        Ok(())
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The text in column `name` of `row` (None for a number or an unknown column).
    pub fn text<'r>(&self, row: &'r [Cell], name: &str) -> Option<&'r str> {
        match row.get(self.column(name)?)? {
            Cell::Text(s) => Some(s),
            _ => None,
        }
    }

    /// The number in column `name` of `row` (None for text, which an empty cell is).
    pub fn num(&self, row: &[Cell], name: &str) -> Option<f64> {
        match row.get(self.column(name)?)? {
            Cell::Num(x) => Some(*x),
            Cell::Int(i) => Some(*i as f64),
            Cell::Text(_) => None,
        }
    }

    /// The points (column `x`, column `y`) of the rows that `keep` accepts, in row order; rows
    /// without a number in either column are left out. What a figure drawn from its CSV plots.
    pub fn points(&self, x: &str, y: &str, keep: impl Fn(&[Cell]) -> bool) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .filter(|r| keep(r))
            .filter_map(|r| Some((self.num(r, x)?, self.num(r, y)?)))
            .collect()
    }

    /// The points (column `x`, column `y`) of the rows whose text column `column` is `value`:
    /// one group of the table, in row order.
    pub fn group_points(&self, column: &str, value: &str, x: &str, y: &str) -> Vec<(f64, f64)> {
        self.points(x, y, |r| self.text(r, column) == Some(value))
    }

    /// Check row lengths and finiteness of all numbers.
    fn validate(&self) -> Result<(), ReportError> {
        for (r, row) in self.rows.iter().enumerate() {
            if row.len() != self.header.len() {
                return Err(ReportError::RowLength {
                    expected: self.header.len(),
                    got: row.len(),
                });
            }
            for (c, cell) in row.iter().enumerate() {
                if let Cell::Num(x) = cell {
                    if !x.is_finite() {
                        return Err(ReportError::NonFinite {
                            column: self.header[c].clone(),
                            row: r,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// The CSV text of the table (header line, then one line per row, `\n` endings).
    pub fn to_csv_string(&self) -> Result<String, ReportError> {
        self.validate()?;
        let mut out = String::new();
        let line = |cells: Vec<String>, out: &mut String| {
            out.push_str(&cells.join(","));
            out.push('\n');
        };
        line(self.header.iter().map(|h| quote(h)).collect(), &mut out);
        for row in &self.rows {
            line(row.iter().map(format_cell).collect(), &mut out);
        }
        Ok(out)
    }
}

impl Table {
    /// The table of a CSV text as [`Table::to_csv_string`] writes it: the first line the
    /// header, quoted fields with doubled quotes, an integer field an [`Cell::Int`], another
    /// number a [`Cell::Num`], anything else (the empty field too) a [`Cell::Text`]. Writing the
    /// result gives the same text back. A row with as many fields as the header is required.
    pub fn from_csv_str(text: &str) -> Result<Self, ReportError> {
        let mut records = parse_records(text).into_iter();
        let header = records.next().unwrap_or_default();
        let mut t = Table {
            header,
            rows: Vec::new(),
        };
        for fields in records {
            let row = fields.into_iter().map(parse_cell).collect();
            t.push(row)?;
        }
        Ok(t)
    }

    /// [`Table::from_csv_str`] of the file at `path`.
    pub fn read_csv(path: &Path) -> Result<Self, ReportError> {
        Self::from_csv_str(&std::fs::read_to_string(path)?)
    }
}

/// The records of a CSV text, each a list of unquoted fields (a quoted field may hold commas,
/// line breaks and doubled quotes); a last line without its line break is a record too.
fn parse_records(text: &str) -> Vec<Vec<String>> {
    let mut records = Vec::new();
    let (mut record, mut field) = (Vec::new(), String::new());
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') if field.is_empty() => quoted = true,
            (false, ',') => record.push(std::mem::take(&mut field)),
            (false, '\n') => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
            }
            (false, c) => field.push(c),
        }
    }
    if !field.is_empty() || !record.is_empty() {
        record.push(field);
        records.push(record);
    }
    records
}

/// The cell a CSV field stands for: an integer or another number where the writer would
/// write that number as this very field (so `-0` is the number −0, and `1.0`, never written
/// for a number, is text), else text.
fn parse_cell(field: String) -> Cell {
    if let Ok(i) = field.parse::<i64>() {
        if i.to_string() == field {
            return Cell::Int(i);
        }
    }
    match field.parse::<f64>() {
        Ok(x) if x.is_finite() && format_num(x) == field => Cell::Num(x),
        _ => Cell::Text(field),
    }
}

/// Quote a text field if it contains a comma or a quote (or a line break,
/// which would otherwise split the record); quotes are doubled.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Shortest round-trip representation; exponent notation for very small or
/// very large magnitudes (Rust's `{}` never uses an exponent, which would give
/// hundreds of digits for 1e-300).
fn format_num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{}", x)
    } else {
        format!("{:e}", x)
    }
}

fn format_cell(c: &Cell) -> String {
    match c {
        Cell::Text(s) => quote(s),
        Cell::Num(x) => format_num(*x),
        Cell::Int(i) => i.to_string(),
    }
}

/// Write `table` as CSV to `path` (parent directories are created).
/// Fails without writing anything if a number is NaN/inf or a row has the wrong length.
pub fn write_csv(path: &Path, table: &Table) -> Result<(), ReportError> {
    let text = table.to_csv_string()?;
    ensure_parent(path)?;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    f.write_all(text.as_bytes())?;
    f.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join("dualfem_report_tests").join(name)
    }

    /// Every committed CSV of `figures/` reads back into the table that writes the same text.
    #[test]
    fn committed_csvs_read_back_to_the_same_text() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures");
        let mut read = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().and_then(|e| e.to_str()) != Some("csv") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let t = Table::read_csv(&path).unwrap();
            let back = t.to_csv_string().unwrap();
            let first = back.lines().zip(text.lines()).find(|(a, b)| a != b);
            assert!(back == text, "{}: {first:?}", path.display());
            read += 1;
        }
        assert!(read > 30, "{read} CSVs");
        let t = Table::from_csv_str("a,b,c\n\"x, \"\"y\"\"\",1,2.5\n,-3,1e-7").unwrap();
        assert_eq!(t.rows[0][0], Cell::Text("x, \"y\"".into()));
        assert_eq!(t.rows[0][1], Cell::Int(1));
        assert_eq!(
            t.rows[1],
            vec![Cell::Text("".into()), Cell::Int(-3), Cell::Num(1e-7)]
        );
    }

    #[test]
    fn report_table_points_by_group() {
        let mut t = Table::new(&["method", "dofs", "time_s"]);
        t.push(vec!["newton".into(), 10usize.into(), 0.5.into()])
            .unwrap();
        t.push(vec!["peer".into(), 20usize.into(), 1.5.into()])
            .unwrap();
        t.push(vec!["newton".into(), 30usize.into(), "".into()])
            .unwrap();
        t.push(vec!["newton".into(), 40usize.into(), 2.5.into()])
            .unwrap();
        let newton = t.points("dofs", "time_s", |r| t.text(r, "method") == Some("newton"));
        assert_eq!(newton, vec![(10.0, 0.5), (40.0, 2.5)]);
        assert_eq!(t.num(&t.rows[1], "dofs"), Some(20.0));
        assert_eq!(t.text(&t.rows[1], "dofs"), None);
        assert_eq!(t.column("absent"), None);
    }

    #[test]
    fn report_csv_roundtrip() {
        let mut t = Table::new(&["name", "lambda", "step", "p"]);
        t.push(vec![
            "a,b".into(),
            0.1f64.into(),
            3usize.into(),
            1e-300.into(),
        ])
        .unwrap();
        t.push(vec![
            "say \"hi\"".into(),
            (1.0f64 / 3.0).into(),
            (-7i64).into(),
            0.1f32.into(),
        ])
        .unwrap();
        t.push(vec!["plain".into(), 2.0.into(), 0usize.into(), 1e20.into()])
            .unwrap();
        let p = tmp("roundtrip.csv");
        write_csv(&p, &t).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let expected = "name,lambda,step,p\n\
                        \"a,b\",0.1,3,1e-300\n\
                        \"say \"\"hi\"\"\",0.3333333333333333,-7,0.1\n\
                        plain,2,0,1e20\n";
        assert_eq!(text, expected);
        // numbers read back exactly
        let third: f64 = text
            .lines()
            .nth(2)
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(third, 1.0 / 3.0);
        let tiny: f64 = "1e-300".parse().unwrap();
        assert_eq!(tiny, 1e-300);
    }

    #[test]
    fn report_csv_refuses_nan() {
        let mut t = Table::new(&["x", "y"]);
        t.push(vec![1.0.into(), 2.0.into()]).unwrap();
        t.push(vec![1.0.into(), f64::NAN.into()]).unwrap();
        let p = tmp("nan.csv");
        let _ = std::fs::remove_file(&p);
        match write_csv(&p, &t) {
            Err(ReportError::NonFinite { column, row }) => {
                assert_eq!(column, "y");
                assert_eq!(row, 1);
            }
            other => panic!("expected NonFinite, got {other:?}"),
        }
        assert!(!p.exists(), "nothing may be written on error");
        let mut t2 = Table::new(&["x"]);
        t2.push(vec![f64::INFINITY.into()]).unwrap();
        assert!(matches!(
            t2.to_csv_string(),
            Err(ReportError::NonFinite { .. })
        ));
    }

    #[test]
    fn report_csv_row_length() {
        let mut t = Table::new(&["x", "y"]);
        match t.push(vec![1.0.into()]) {
            Err(ReportError::RowLength { expected, got }) => {
                assert_eq!((expected, got), (2, 1))
            }
            other => panic!("expected RowLength, got {other:?}"),
        }
        assert!(t.rows.is_empty());
        // rows are public: write_csv re-checks
        t.rows.push(vec![Cell::Int(1)]);
        assert!(matches!(
            write_csv(&tmp("bad.csv"), &t),
            Err(ReportError::RowLength { .. })
        ));
    }
}
