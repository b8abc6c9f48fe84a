//! Plain data that scenarios return: tables, figure series, report sections.

/// One column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Numbers (NaN: no value).
    Num(String, Vec<f64>),
    /// Text.
    Text(String, Vec<String>),
}

impl Column {
    /// The column name.
    pub fn name(&self) -> &str {
        match self {
            Column::Num(n, _) | Column::Text(n, _) => n,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::Num(_, v) => v.len(),
            Column::Text(_, v) => v.len(),
        }
    }

    /// Whether the column is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A table written as one CSV file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// File stem, e.g. `fig4-21`.
    pub name: String,
    /// Columns, all of one length.
    pub columns: Vec<Column>,
}

impl Table {
    /// An empty table.
    pub fn new(name: impl Into<String>) -> Table {
        Table {
            name: name.into(),
            columns: Vec::new(),
        }
    }

    /// Appends a numeric column.
    pub fn num(&mut self, name: impl Into<String>, values: Vec<f64>) {
        self.columns.push(Column::Num(name.into(), values));
    }

    /// Appends a text column.
    pub fn text(&mut self, name: impl Into<String>, values: Vec<String>) {
        self.columns.push(Column::Text(name.into(), values));
    }

    /// Number of rows (of the first column).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }
}

/// One line (or set of points) of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Draw markers only (a scatter), not a line.
    pub points: bool,
    /// Dashed line (e.g. a surrogate drawn over its reference).
    pub dashed: bool,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series {
            label: label.into(),
            x,
            y,
            points: false,
            dashed: false,
        }
    }
}

/// A figure: an x–y chart written as PNG and SVG.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File stem.
    pub name: String,
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
}

/// A heat map: a value over a grid of two factors, written as PNG and SVG.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// File stem.
    pub name: String,
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Colour-bar label with unit.
    pub z_label: String,
    /// Column values (x levels).
    pub x: Vec<f64>,
    /// Row values (y levels).
    pub y: Vec<f64>,
    /// `z[row * x.len() + col]`; NaN: no value.
    pub z: Vec<f64>,
}

/// A report section: what was computed and the measured numbers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Scenario name.
    pub name: String,
    /// Heading.
    pub title: String,
    /// Markdown paragraphs (and Markdown tables) with the numbers.
    pub text: String,
    /// Data tables (one CSV each).
    pub tables: Vec<Table>,
    /// Figures.
    pub figures: Vec<Figure>,
    /// Heat maps of two-factor results.
    pub heatmaps: Vec<HeatMap>,
}
