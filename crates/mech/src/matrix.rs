//! A dense matrix of expressions (SymPy's `Matrix`, for the outputs of the methods).

use std::fmt;
use std::ops::Index;

use sinew_sym::{Arena, Expr, FxHashMap, Node};

use crate::error::Result;

/// A dense, row-major matrix of expressions of one arena. Column vectors (`forcing`, `to_matrix`)
/// are `n×1` matrices.
///
/// ```
/// use sinew_sym::Arena;
/// use sinew_mech::Matrix;
/// let a = Arena::new();
/// let x = a.symbol("x");
/// let m = Matrix::new(&a, 2, 2, vec![x, a.int(0), a.int(1), a.mul(x, x)]);
/// assert_eq!(m[(1, 1)], a.powi(x, 2));
/// assert_eq!(m.eval(|_| Some(3.0))?, vec![3.0, 0.0, 1.0, 9.0]);
/// # Ok::<(), sinew_mech::MechError>(())
/// ```
#[derive(Clone)]
pub struct Matrix<'a> {
    arena: &'a Arena,
    rows: usize,
    cols: usize,
    data: Vec<Expr>,
}

impl<'a> Matrix<'a> {
    /// A `rows × cols` matrix from its entries in row-major order.
    ///
    /// # Panics
    /// If `data.len() != rows * cols`.
    pub fn new(arena: &'a Arena, rows: usize, cols: usize, data: Vec<Expr>) -> Matrix<'a> {
        assert_eq!(data.len(), rows * cols, "matrix data length");
        Matrix {
            arena,
            rows,
            cols,
            data,
        }
    }

    /// A column vector.
    pub fn column(arena: &'a Arena, data: Vec<Expr>) -> Matrix<'a> {
        let n = data.len();
        Matrix::new(arena, n, 1, data)
    }

    /// A matrix from rows of equal length.
    ///
    /// # Panics
    /// If the rows have different lengths.
    pub fn from_rows(arena: &'a Arena, rows: Vec<Vec<Expr>>) -> Matrix<'a> {
        let r = rows.len();
        let c = rows.first().map_or(0, Vec::len);
        let mut data = Vec::with_capacity(r * c);
        for row in rows {
            assert_eq!(row.len(), c, "rows of different lengths");
            data.extend(row);
        }
        Matrix::new(arena, r, c, data)
    }

    /// The `rows × cols` zero matrix.
    pub fn zeros(arena: &'a Arena, rows: usize, cols: usize) -> Matrix<'a> {
        Matrix::new(arena, rows, cols, vec![arena.int(0); rows * cols])
    }

    /// The `n × n` identity.
    pub fn eye(arena: &'a Arena, n: usize) -> Matrix<'a> {
        let mut m = Matrix::zeros(arena, n, n);
        for i in 0..n {
            m.data[i * n + i] = arena.int(1);
        }
        m
    }

    /// The arena the entries live in.
    pub fn arena(&self) -> &'a Arena {
        self.arena
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// True for a matrix without entries.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The entries in row-major order.
    pub fn as_slice(&self) -> &[Expr] {
        &self.data
    }

    /// The entries in row-major order, by value.
    pub fn into_vec(self) -> Vec<Expr> {
        self.data
    }

    /// Row `i` as a slice.
    pub fn row(&self, i: usize) -> &[Expr] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// The rows as vectors.
    pub fn to_rows(&self) -> Vec<Vec<Expr>> {
        (0..self.rows).map(|i| self.row(i).to_vec()).collect()
    }

    /// The transpose.
    pub fn transpose(&self) -> Matrix<'a> {
        let mut data = Vec::with_capacity(self.data.len());
        for j in 0..self.cols {
            for i in 0..self.rows {
                data.push(self[(i, j)]);
            }
        }
        Matrix::new(self.arena, self.cols, self.rows, data)
    }

    /// `self` stacked above `below` (SymPy's `col_join`).
    ///
    /// # Panics
    /// If the column counts differ (an empty matrix joins anything).
    pub fn col_join(&self, below: &Matrix<'a>) -> Matrix<'a> {
        if self.is_empty() {
            return below.clone();
        }
        if below.is_empty() {
            return self.clone();
        }
        assert_eq!(self.cols, below.cols, "col_join: column counts differ");
        let mut data = self.data.clone();
        data.extend_from_slice(&below.data);
        Matrix::new(self.arena, self.rows + below.rows, self.cols, data)
    }

    /// `self` beside `right` (SymPy's `row_join`).
    ///
    /// # Panics
    /// If the row counts differ (an empty matrix joins anything).
    pub fn row_join(&self, right: &Matrix<'a>) -> Matrix<'a> {
        if self.is_empty() {
            return right.clone();
        }
        if right.is_empty() {
            return self.clone();
        }
        assert_eq!(self.rows, right.rows, "row_join: row counts differ");
        let mut data = Vec::with_capacity(self.data.len() + right.data.len());
        for i in 0..self.rows {
            data.extend_from_slice(self.row(i));
            data.extend_from_slice(right.row(i));
        }
        Matrix::new(self.arena, self.rows, self.cols + right.cols, data)
    }

    /// The block-diagonal matrix `[[self, 0], [0, other]]`.
    pub fn block_diag(&self, other: &Matrix<'a>) -> Matrix<'a> {
        let top = self.row_join_zeros(other.cols);
        let bottom = Matrix::zeros(self.arena, other.rows, self.cols).row_join(other);
        if self.rows == 0 {
            return bottom;
        }
        if other.rows == 0 {
            return top;
        }
        top.col_join(&bottom)
    }

    fn row_join_zeros(&self, cols: usize) -> Matrix<'a> {
        if cols == 0 {
            return self.clone();
        }
        self.row_join(&Matrix::zeros(self.arena, self.rows, cols))
    }

    /// Applies `f` to every entry.
    pub fn map(&self, f: impl FnMut(&Expr) -> Expr) -> Matrix<'a> {
        Matrix::new(
            self.arena,
            self.rows,
            self.cols,
            self.data.iter().map(f).collect(),
        )
    }

    /// The total time derivative of every entry (SymPy's `m.diff(t)`).
    pub fn dt(&self) -> Matrix<'a> {
        Matrix::new(
            self.arena,
            self.rows,
            self.cols,
            self.arena.dt_many(&self.data),
        )
    }

    /// The partial derivative of every entry with respect to the atom `var`.
    pub fn diff(&self, var: Expr) -> Result<Matrix<'a>> {
        Ok(Matrix::new(
            self.arena,
            self.rows,
            self.cols,
            self.arena.diff_many(&self.data, var)?,
        ))
    }

    /// The Jacobian of a column vector with respect to the atoms `vars`.
    pub fn jacobian(&self, vars: &[Expr]) -> Result<Matrix<'a>> {
        let n = self.data.len();
        let mut data = vec![self.arena.int(0); n * vars.len()];
        for (j, &v) in vars.iter().enumerate() {
            for (i, d) in self.arena.diff_many(&self.data, v)?.into_iter().enumerate() {
                data[i * vars.len() + j] = d;
            }
        }
        Ok(Matrix::new(self.arena, n, vars.len(), data))
    }

    /// Substitutes in every entry.
    pub fn subs(&self, map: &FxHashMap<Expr, Expr>) -> Matrix<'a> {
        Matrix::new(
            self.arena,
            self.rows,
            self.cols,
            self.arena.subs_many(&self.data, map),
        )
    }

    /// The dynamic symbols (functions of time and their derivatives) the entries depend on, in id
    /// order (SymPy's `find_dynamicsymbols`).
    pub fn find_dynamicsymbols(&self) -> Vec<Expr> {
        let a = self.arena;
        a.atoms(&self.data)
            .into_iter()
            .filter(|&e| a.with_node(e, |n| matches!(n, Node::Dynamic(..))))
            .collect()
    }

    /// The constant symbols and the time the entries depend on (SymPy's `free_symbols`).
    pub fn free_symbols(&self) -> Vec<Expr> {
        let a = self.arena;
        a.atoms(&self.data)
            .into_iter()
            .filter(|&e| a.with_node(e, |n| matches!(n, Node::Symbol(_) | Node::Time)))
            .collect()
    }

    /// Evaluates every entry (row-major) with `value` giving each atom's value.
    pub fn eval(&self, value: impl Fn(Expr) -> Option<f64>) -> Result<Vec<f64>> {
        Ok(self.arena.eval_many(&self.data, value)?)
    }
}

impl Index<(usize, usize)> for Matrix<'_> {
    type Output = Expr;
    fn index(&self, (i, j): (usize, usize)) -> &Expr {
        assert!(i < self.rows && j < self.cols, "matrix index out of range");
        &self.data[i * self.cols + j]
    }
}

impl Index<usize> for Matrix<'_> {
    type Output = Expr;
    /// Entry `k` in row-major order (for column vectors, the `k`-th element).
    fn index(&self, k: usize) -> &Expr {
        &self.data[k]
    }
}

impl AsRef<[Expr]> for Matrix<'_> {
    fn as_ref(&self) -> &[Expr] {
        &self.data
    }
}

impl PartialEq for Matrix<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.arena, other.arena)
            && self.rows == other.rows
            && self.cols == other.cols
            && self.data == other.data
    }
}

impl fmt::Display for Matrix<'_> {
    /// SymPy-like: `Matrix([[a, b], [c, d]])`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Matrix([")?;
        for i in 0..self.rows {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "[")?;
            for (j, &e) in self.row(i).iter().enumerate() {
                if j > 0 {
                    write!(f, ", ")?;
                }
                write!(f, "{}", self.arena.display(e))?;
            }
            write!(f, "]")?;
        }
        write!(f, "])")
    }
}

impl fmt::Debug for Matrix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}
