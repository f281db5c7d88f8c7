//! A plain-text table with aligned columns (widths counted in characters, so `m/s²` and `θ`
//! line up).

/// Header rows and data rows; the columns listed in `left` are left-aligned, the rest
/// right-aligned.
pub struct Table {
    header: Vec<Vec<String>>,
    rows: Vec<Vec<String>>,
    left: Vec<usize>,
}

impl Table {
    pub fn new(header: &[&[&str]], left: &[usize]) -> Table {
        Table {
            header: header
                .iter()
                .map(|r| r.iter().map(|s| s.to_string()).collect())
                .collect(),
            rows: Vec::new(),
            left: left.to_vec(),
        }
    }

    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    pub fn render(&self) -> String {
        let all = || self.header.iter().chain(&self.rows);
        let cols = all().map(Vec::len).max().unwrap_or(0);
        let mut width = vec![0; cols];
        for r in all() {
            for (i, c) in r.iter().enumerate() {
                width[i] = width[i].max(c.chars().count());
            }
        }
        let mut out = String::new();
        for r in all() {
            let mut line = String::new();
            for (i, c) in r.iter().enumerate() {
                if i > 0 {
                    line.push_str("  ");
                }
                let pad = " ".repeat(width[i] - c.chars().count());
                if self.left.contains(&i) {
                    line.push_str(c);
                    line.push_str(&pad);
                } else {
                    line.push_str(&pad);
                    line.push_str(c);
                }
            }
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }
}
