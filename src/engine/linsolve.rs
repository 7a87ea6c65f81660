//! TEMPORARY dense stand-in with the API of the faer-based sparse LDLᵀ (replaced on merge of branch linsolve).

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum LinsolveError {
    Pattern(String),
    Singular { pivot: usize },
    NotFinite,
}

impl fmt::Display for LinsolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self:?}")
    }
}
impl std::error::Error for LinsolveError {}

#[derive(Clone, Debug)]
pub struct SparseLdlt {
    n: usize,
    a: Vec<f64>,
    lu: Vec<f64>,
}

impl SparseLdlt {
    pub fn new(n: usize, _entries: &[(usize, usize)]) -> Result<Self, LinsolveError> {
        Ok(Self {
            n,
            a: vec![0.0; n * n],
            lu: vec![0.0; n * n],
        })
    }
    pub fn dim(&self) -> usize {
        self.n
    }
    pub fn slot(&self, i: usize, j: usize) -> usize {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        i * self.n + j
    }
    pub fn clear(&mut self) {
        self.a.iter_mut().for_each(|v| *v = 0.0);
    }
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let s = self.slot(i, j);
        self.a[s] += v;
    }
    pub fn factorize(&mut self) -> Result<(), LinsolveError> {
        let n = self.n;
        for i in 0..n {
            for j in 0..n {
                self.lu[i * n + j] = if i <= j {
                    self.a[i * n + j]
                } else {
                    self.a[j * n + i]
                };
            }
        }
        for k in 0..n {
            let p = self.lu[k * n + k];
            if !p.is_finite() {
                return Err(LinsolveError::NotFinite);
            }
            if p == 0.0 {
                return Err(LinsolveError::Singular { pivot: k });
            }
            for i in k + 1..n {
                let f = self.lu[i * n + k] / p;
                if f != 0.0 {
                    self.lu[i * n + k] = f;
                    for j in k + 1..n {
                        self.lu[i * n + j] -= f * self.lu[k * n + j];
                    }
                }
            }
        }
        Ok(())
    }
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            let mut s = b[i];
            for j in 0..i {
                s -= self.lu[i * n + j] * b[j];
            }
            b[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s -= self.lu[i * n + j] * b[j];
            }
            b[i] = s / self.lu[i * n + i];
        }
    }
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            y[i] = 0.0;
            for j in 0..n {
                y[i] += self.a[self.slot(i, j)] * x[j];
            }
        }
    }
}
