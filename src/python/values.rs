//! Small value types seen from Python: `Vector3`, `Vector2`, `Quaternion` (minieigen-like),
//! and the conversions that accept plain tuples, lists and numpy arrays.

#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyModule, PyTuple};

/// Extract `N` floats from a vector object or any sequence; `what` names the argument.
pub fn extract_arr<const N: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    if N == 3 {
        if let Ok(v) = obj.cast::<Vector3>() {
            let v = v.borrow();
            let mut r = [0.0; N];
            r.copy_from_slice(&v.v[..N]);
            return check_finite_arr(r, what);
        }
    }
    if N == 2 {
        if let Ok(v) = obj.cast::<Vector2>() {
            let v = v.borrow();
            let mut r = [0.0; N];
            r.copy_from_slice(&v.v[..N]);
            return check_finite_arr(r, what);
        }
    }
    if obj.is_instance_of::<pyo3::types::PyString>()
        || obj.is_instance_of::<pyo3::types::PyBytes>()
        || obj.is_instance_of::<pyo3::types::PyByteArray>()
    {
        return Err(PyTypeError::new_err(format!(
            "{what}: expected a sequence of {N} numbers, got {}",
            type_name(obj)
        )));
    }
    let seq: Vec<f64> = match obj.extract::<Vec<f64>>() {
        Ok(s) => s,
        Err(_) => {
            // numpy arrays and other iterables
            let mut out = Vec::new();
            let it = obj.try_iter().map_err(|_| {
                PyTypeError::new_err(format!("{what}: expected a sequence of {N} numbers, got {}", type_name(obj)))
            })?;
            for x in it {
                out.push(x?.extract::<f64>().map_err(|_| {
                    PyTypeError::new_err(format!("{what}: expected a sequence of {N} numbers, got {}", type_name(obj)))
                })?);
            }
            out
        }
    };
    if seq.len() != N {
        return Err(PyValueError::new_err(format!("{what}: expected {N} components, got {}", seq.len())));
    }
    let mut r = [0.0; N];
    r.copy_from_slice(&seq);
    check_finite_arr(r, what)
}

fn check_finite_arr<const N: usize>(r: [f64; N], what: &str) -> PyResult<[f64; N]> {
    if r.iter().all(|x| x.is_finite()) {
        Ok(r)
    } else {
        Err(PyValueError::new_err(format!("{what}: components must be finite numbers (got {r:?})")))
    }
}

/// A finite float argument.
pub fn finite(x: f64, what: &str) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PyValueError::new_err(format!("{what} = {x} is out of range: must be a finite number")))
    }
}

/// Python type name of an object (for messages).
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

/// Python-style shortest round-trip text of a number, without a trailing `.0` (minieigen's
/// style: `Vector3(1,0.5,1e-20)`).
pub fn num_repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let s = format!("{x:?}");
    let s = match s.find('e') {
        // Rust writes `1e-7` / `1.5e20`; Python writes `1e-07` / `1.5e+20`.
        Some(k) => {
            let (mant, exp) = (&s[..k], &s[k + 1..]);
            let (sign, digits) = match exp.strip_prefix('-') {
                Some(d) => ("-", d),
                None => ("+", exp),
            };
            let mant = mant.strip_suffix(".0").unwrap_or(mant);
            format!("{mant}e{sign}{digits:0>2}")
        }
        None => s,
    };
    match s.strip_suffix(".0") {
        Some(t) => t.to_string(),
        None => s,
    }
}

/// The Python-side module with the pure-Python minieigen types (`Matrix3`, `Vector6`...).
fn minieigen_module(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("sudodem.minieigen")
}

/// A `sudodem.minieigen` matrix (`Matrix2`, `Matrix3`) from its row-major elements.
fn make_matrix<'py>(py: Python<'py>, name: &str, flat: &[f64]) -> PyResult<Bound<'py, PyAny>> {
    minieigen_module(py)?.getattr(name)?.call1(PyTuple::new(py, flat)?)
}

/// A 3×3 matrix read from a matrix object or a nested sequence (None if it is not one).
fn extract_mat3(obj: &Bound<'_, PyAny>) -> Option<nalgebra::Matrix3<f64>> {
    let rows: Vec<Vec<f64>> = obj.extract().ok()?;
    if rows.len() != 3 || rows.iter().any(|r| r.len() != 3) {
        return None;
    }
    Some(nalgebra::Matrix3::from_fn(|i, j| rows[i][j]))
}

/// A class attribute whose every access returns a fresh copy of `value` (minieigen's constants
/// such as `Vector3.Zero` behave as values: modifying the one you got does not change the next).
#[pyclass(module = "sudodem._core", name = "_ClassConstant", frozen)]
pub struct ClassConst {
    value: Py<PyAny>,
}

#[pymethods]
impl ClassConst {
    fn __get__<'py>(
        &self,
        py: Python<'py>,
        _instance: &Bound<'py, PyAny>,
        _owner: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let v = self.value.bind(py);
        v.get_type().call1((v,))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(self.value.bind(py).repr()?.to_string())
    }
}

fn class_const<T: pyo3::PyClass + Into<pyo3::PyClassInitializer<T>>>(py: Python<'_>, v: T) -> PyResult<ClassConst> {
    Ok(ClassConst { value: Py::new(py, v)?.into_any() })
}

/// numpy calls `obj.sum(axis=None, out=None)` (also `mean`, `prod`) for `numpy.sum(obj)`: with all
/// such arguments None, answer as minieigen does; otherwise let numpy reduce the array.
fn np_reduce(
    slf: &Bound<'_, PyAny>,
    name: &str,
    args: &Bound<'_, PyTuple>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Option<Py<PyAny>>> {
    let mut plain = args.iter().all(|a| a.is_none());
    if let Some(kw) = kwargs {
        for (_, v) in kw.iter() {
            plain &= v.is_none();
        }
    }
    if plain {
        return Ok(None);
    }
    let py = slf.py();
    let a = py.import("numpy")?.call_method1("asarray", (slf,))?;
    Ok(Some(a.getattr(name)?.call(args, kwargs)?.unbind()))
}

/// numpy's `__array_ufunc__` protocol: shared with the Python types, see `sudodem.minieigen`.
fn array_ufunc<'py>(
    slf: &Bound<'py, PyAny>,
    ufunc: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
    inputs: &Bound<'py, PyTuple>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let py = slf.py();
    let mut all: Vec<Bound<'py, PyAny>> = vec![slf.clone(), ufunc.clone(), method.clone()];
    all.extend(inputs.iter());
    minieigen_module(py)?.getattr("_array_ufunc")?.call(PyTuple::new(py, all)?, kwargs)
}

macro_rules! vector_class {
    ($name:ident, $pyname:literal, $n:expr, $mat:literal, [$($comp:ident = $i:expr),*], { $($extra:tt)* }) => {
        /// A small fixed-size vector (minieigen-compatible).
        #[pyclass(name = $pyname, module = "sudodem._core", from_py_object, sequence)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name {
            /// Components.
            pub v: [f64; $n],
        }

        impl $name {
            /// From an array.
            pub fn from_arr(v: [f64; $n]) -> Self {
                $name { v }
            }
            fn unit_arr(i: usize) -> [f64; $n] {
                let mut v = [0.0; $n];
                v[i] = 1.0;
                v
            }
        }

        #[pymethods]
        impl $name {
            #[new]
            #[pyo3(signature = (*args))]
            fn py_new(args: &Bound<'_, PyTuple>) -> PyResult<Self> {
                match args.len() {
                    0 => Ok($name { v: [0.0; $n] }),
                    1 => Ok($name { v: extract_arr::<$n>(&args.get_item(0)?, $pyname)? }),
                    $n => {
                        let mut v = [0.0; $n];
                        for i in 0..$n {
                            let a = args.get_item(i)?;
                            v[i] = a.extract::<f64>().map_err(|_| {
                                PyTypeError::new_err(format!("{}(): component {} must be a number, got {}", $pyname, i, type_name(&a)))
                            })?;
                        }
                        Ok($name { v })
                    }
                    k => Err(PyTypeError::new_err(format!(
                        "{}() takes 0 arguments, 1 (a sequence of {} numbers) or {} numbers ({} given)", $pyname, $n, $n, k
                    ))),
                }
            }
            $(
                #[getter]
                fn $comp(&self) -> f64 { self.v[$i] }
            )*
            fn __len__(&self) -> usize { $n }
            fn __getitem__(&self, i: isize) -> PyResult<f64> {
                let k = if i < 0 { i + $n } else { i };
                if (0..$n).contains(&k) { Ok(self.v[k as usize]) } else { Err(PyIndexError::new_err("index out of range")) }
            }
            fn __setitem__(&mut self, i: isize, x: f64) -> PyResult<()> {
                let k = if i < 0 { i + $n } else { i };
                if (0..$n).contains(&k) { self.v[k as usize] = x; Ok(()) } else { Err(PyIndexError::new_err("index out of range")) }
            }
            fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                Ok(PyList::new(py, self.v)?.into_any().try_iter()?.into_any())
            }
            fn __repr__(&self) -> String {
                let parts: Vec<String> = self.v.iter().map(|x| num_repr(*x)).collect();
                format!("{}({})", $pyname, parts.join(","))
            }
            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                extract_arr::<$n>(other, "other").map(|o| o == self.v).unwrap_or(false)
            }
            fn __ne__(&self, other: &Bound<'_, PyAny>) -> bool { !self.__eq__(other) }
            fn __add__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
                let o = extract_arr::<$n>(o, "operand")?;
                let mut v = self.v; for i in 0..$n { v[i] += o[i]; } Ok($name { v })
            }
            fn __radd__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> { self.__add__(o) }
            fn __sub__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
                let o = extract_arr::<$n>(o, "operand")?;
                let mut v = self.v; for i in 0..$n { v[i] -= o[i]; } Ok($name { v })
            }
            fn __rsub__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
                let o = extract_arr::<$n>(o, "operand")?;
                let mut v = o; for i in 0..$n { v[i] -= self.v[i]; } Ok($name { v })
            }
            // A non-number operand (a matrix) gives NotImplemented, so `v * m` reaches `Matrix.__rmul__`.
            fn __mul__(&self, s: f64) -> Self { let mut v = self.v; for x in v.iter_mut() { *x *= s; } $name { v } }
            fn __rmul__(&self, s: f64) -> Self { self.__mul__(s) }
            fn __truediv__(&self, s: f64) -> Self { self.__mul__(1.0 / s) }
            fn __neg__(&self) -> Self { self.__mul__(-1.0) }
            fn __pos__(&self) -> Self { *self }
            /// Euclidean norm.
            fn norm(&self) -> f64 { self.v.iter().map(|x| x * x).sum::<f64>().sqrt() }
            /// Squared Euclidean norm.
            #[pyo3(name = "squaredNorm")]
            fn squared_norm(&self) -> f64 { self.v.iter().map(|x| x * x).sum::<f64>() }
            /// Unit vector of the same direction.
            fn normalized(&self) -> Self { let n = self.norm(); self.__mul__(1.0 / n) }
            /// Normalise in place.
            fn normalize(&mut self) { let n = self.norm(); for x in self.v.iter_mut() { *x /= n; } }
            /// Scalar product.
            fn dot(&self, o: &Bound<'_, PyAny>) -> PyResult<f64> {
                let o = extract_arr::<$n>(o, "other")?;
                Ok((0..$n).map(|i| self.v[i] * o[i]).sum())
            }
            /// Outer product `self ⊗ other` (a matrix: element `[i,j]` is `self[i]*other[j]`).
            fn outer<'py>(&self, py: Python<'py>, o: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                let o = extract_arr::<$n>(o, "other")?;
                let mut flat = Vec::with_capacity($n * $n);
                for i in 0..$n { for j in 0..$n { flat.push(self.v[i] * o[j]); } }
                make_matrix(py, $mat, &flat)
            }
            /// Diagonal matrix with this vector on the diagonal.
            #[pyo3(name = "asDiagonal")]
            fn as_diagonal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                let mut flat = vec![0.0; $n * $n];
                for i in 0..$n { flat[i * $n + i] = self.v[i]; }
                make_matrix(py, $mat, &flat)
            }
            /// Largest component.
            #[pyo3(name = "maxCoeff")]
            fn max_coeff(&self) -> f64 { self.v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) }
            /// Smallest component.
            #[pyo3(name = "minCoeff")]
            fn min_coeff(&self) -> f64 { self.v.iter().cloned().fold(f64::INFINITY, f64::min) }
            /// Largest absolute value of the components.
            #[pyo3(name = "maxAbsCoeff")]
            fn max_abs_coeff(&self) -> f64 { self.v.iter().map(|x| x.abs()).fold(0.0, f64::max) }
            /// Sum of components.
            #[pyo3(signature = (*args, **kwargs))]
            fn sum(slf: &Bound<'_, Self>, args: &Bound<'_, PyTuple>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
                if let Some(r) = np_reduce(slf.as_any(), "sum", args, kwargs)? { return Ok(r); }
                let s: f64 = slf.borrow().v.iter().sum();
                Ok(s.into_pyobject(slf.py())?.into_any().unbind())
            }
            /// Mean of components.
            #[pyo3(signature = (*args, **kwargs))]
            fn mean(slf: &Bound<'_, Self>, args: &Bound<'_, PyTuple>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
                if let Some(r) = np_reduce(slf.as_any(), "mean", args, kwargs)? { return Ok(r); }
                let s: f64 = slf.borrow().v.iter().sum::<f64>() / ($n as f64);
                Ok(s.into_pyobject(slf.py())?.into_any().unbind())
            }
            /// Product of components.
            #[pyo3(signature = (*args, **kwargs))]
            fn prod(slf: &Bound<'_, Self>, args: &Bound<'_, PyTuple>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
                if let Some(r) = np_reduce(slf.as_any(), "prod", args, kwargs)? { return Ok(r); }
                let s: f64 = slf.borrow().v.iter().product();
                Ok(s.into_pyobject(slf.py())?.into_any().unbind())
            }
            /// Approximate equality: `|self-other| <= prec * min(|self|, |other|)` (Eigen's rule).
            #[pyo3(name = "isApprox", signature = (other, prec = 1e-12))]
            fn is_approx(&self, other: &Bound<'_, PyAny>, prec: f64) -> PyResult<bool> {
                let o = extract_arr::<$n>(other, "other")?;
                let d: f64 = (0..$n).map(|i| (self.v[i] - o[i]).powi(2)).sum();
                let a: f64 = self.v.iter().map(|x| x * x).sum();
                let b: f64 = o.iter().map(|x| x * x).sum();
                Ok(d <= prec * prec * a.min(b))
            }
            /// Copy with components of absolute value at most `absTol` set to zero.
            #[pyo3(signature = (absTol = 1e-6))]
            #[allow(non_snake_case)]
            fn pruned(&self, absTol: f64) -> Self {
                let mut v = self.v;
                for x in v.iter_mut() { if x.abs() <= absTol && *x != 0.0 { *x = 0.0; } }
                $name { v }
            }
            /// Number of rows (the size).
            fn rows(&self) -> usize { $n }
            /// Number of columns (1).
            fn cols(&self) -> usize { 1 }
            /// Components as a list.
            fn tolist(&self) -> Vec<f64> { self.v.to_vec() }
            /// numpy conversion (`numpy.array(v)` gives a float array).
            #[pyo3(signature = (dtype = None, copy = None))]
            fn __array__<'py>(&self, py: Python<'py>, dtype: Option<Bound<'py, PyAny>>, copy: Option<bool>) -> PyResult<Bound<'py, PyAny>> {
                let _ = copy;
                let a = numpy::PyArray1::from_slice(py, &self.v).into_any();
                match dtype {
                    Some(d) => a.call_method1("astype", (d,)),
                    None => Ok(a),
                }
            }
            /// numpy ufuncs: `numpy_scalar * v` stays a vector, anything else is done by numpy on the array.
            #[pyo3(signature = (ufunc, method, *inputs, **kwargs))]
            fn __array_ufunc__<'py>(
                slf: &Bound<'py, Self>, ufunc: &Bound<'py, PyAny>, method: &Bound<'py, PyAny>,
                inputs: &Bound<'py, PyTuple>, kwargs: Option<&Bound<'py, PyDict>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                array_ufunc(slf.as_any(), ufunc, method, inputs, kwargs)
            }
            fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Vec<f64>,))> {
                Ok((py.get_type::<$name>().into_any(), (self.v.to_vec(),)))
            }
            /// The unit vector along axis `i`.
            #[staticmethod]
            #[pyo3(name = "Unit")]
            fn unit(i: isize) -> PyResult<Self> {
                let k = if i < 0 { i + $n } else { i };
                if (0..$n).contains(&k) { Ok($name { v: Self::unit_arr(k as usize) }) } else { Err(PyIndexError::new_err("index out of range")) }
            }
            /// A vector of random components between 0 and 1.
            #[staticmethod]
            #[pyo3(name = "Random")]
            fn random(py: Python<'_>) -> PyResult<Self> {
                let r = py.import("random")?;
                let mut v = [0.0; $n];
                for x in v.iter_mut() { *x = r.call_method0("random")?.extract()?; }
                Ok($name { v })
            }
            /// The zero vector.
            #[classattr]
            #[allow(non_snake_case)]
            fn Zero(py: Python<'_>) -> PyResult<ClassConst> { class_const(py, $name { v: [0.0; $n] }) }
            /// The vector of ones.
            #[classattr]
            #[allow(non_snake_case)]
            fn Ones(py: Python<'_>) -> PyResult<ClassConst> { class_const(py, $name { v: [1.0; $n] }) }
            /// The first unit vector (Eigen's `Identity` of a column vector).
            #[classattr]
            #[allow(non_snake_case)]
            fn Identity(py: Python<'_>) -> PyResult<ClassConst> { class_const(py, $name { v: Self::unit_arr(0) }) }
            /// Unit vector along x.
            #[classattr]
            #[allow(non_snake_case)]
            fn UnitX(py: Python<'_>) -> PyResult<ClassConst> { class_const(py, $name { v: Self::unit_arr(0) }) }
            /// Unit vector along y.
            #[classattr]
            #[allow(non_snake_case)]
            fn UnitY(py: Python<'_>) -> PyResult<ClassConst> { class_const(py, $name { v: Self::unit_arr(1) }) }
            $($extra)*
        }
    };
}

vector_class!(Vector3, "Vector3", 3, "Matrix3", [x = 0, y = 1, z = 2], {
    /// Vector product.
    fn cross(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
        let o = extract_arr::<3>(o, "other")?;
        let a = self.v;
        Ok(Vector3 { v: [a[1] * o[2] - a[2] * o[1], a[2] * o[0] - a[0] * o[2], a[0] * o[1] - a[1] * o[0]] })
    }
    /// Unit vector along z.
    #[classattr]
    #[allow(non_snake_case)]
    fn UnitZ(py: Python<'_>) -> PyResult<ClassConst> {
        class_const(py, Vector3 { v: [0.0, 0.0, 1.0] })
    }
    /// `Vector2(x, y)`.
    fn xy(&self) -> Vector2 {
        Vector2 { v: [self.v[0], self.v[1]] }
    }
    /// `Vector2(y, x)`.
    fn yx(&self) -> Vector2 {
        Vector2 { v: [self.v[1], self.v[0]] }
    }
    /// `Vector2(x, z)`.
    fn xz(&self) -> Vector2 {
        Vector2 { v: [self.v[0], self.v[2]] }
    }
    /// `Vector2(z, x)`.
    fn zx(&self) -> Vector2 {
        Vector2 { v: [self.v[2], self.v[0]] }
    }
    /// `Vector2(y, z)`.
    fn yz(&self) -> Vector2 {
        Vector2 { v: [self.v[1], self.v[2]] }
    }
    /// `Vector2(z, y)`.
    fn zy(&self) -> Vector2 {
        Vector2 { v: [self.v[2], self.v[1]] }
    }
});
vector_class!(Vector2, "Vector2", 2, "Matrix2", [x = 0, y = 1], {});

/// A rotation quaternion: `Quaternion(w, x, y, z)`, `Quaternion(axis, angle)`, `Quaternion(angle, axis)`,
/// `Quaternion(rotation_matrix)`; indexing is in Eigen's storage order `q[0..4] = x, y, z, w`.
#[pyclass(name = "Quaternion", module = "sudodem._core", from_py_object)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion {
    /// The unit quaternion.
    pub q: nalgebra::UnitQuaternion<f64>,
}

/// Extract a rotation from a Quaternion or a (w, x, y, z) sequence.
pub fn extract_quat(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<nalgebra::UnitQuaternion<f64>> {
    if let Ok(q) = obj.cast::<Quaternion>() {
        return Ok(q.borrow().q);
    }
    let a = extract_arr::<4>(obj, what)?;
    // Scale by the largest component first: the norm of (1e300, 1e300, 0, 0) overflows, that of
    // (1e-200, ...) underflows, but the rotation they stand for is well defined.
    let m = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 {
        return Err(PyValueError::new_err(format!("{what}: a zero quaternion is not a rotation")));
    }
    let q = nalgebra::Quaternion::new(a[0] / m, a[1] / m, a[2] / m, a[3] / m);
    let u = nalgebra::UnitQuaternion::from_quaternion(q);
    if !(u.coords.iter().all(|x| x.is_finite()) && (u.norm() - 1.0).abs() < 1e-12) {
        return Err(PyValueError::new_err(format!(
            "{what}: ({}, {}, {}, {}) is not a rotation",
            a[0], a[1], a[2], a[3]
        )));
    }
    Ok(u)
}

fn axis_angle_quat(axis: [f64; 3], angle: f64) -> nalgebra::UnitQuaternion<f64> {
    // Scale by the largest component first so that the norm of a huge axis cannot overflow.
    let m = axis.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || !angle.is_finite() {
        return nalgebra::UnitQuaternion::identity();
    }
    let ax = nalgebra::Vector3::new(axis[0] / m, axis[1] / m, axis[2] / m);
    nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(ax), angle)
}

fn matrix_quat(m: nalgebra::Matrix3<f64>) -> PyResult<nalgebra::UnitQuaternion<f64>> {
    if !m.iter().all(|x| x.is_finite()) {
        return Err(PyValueError::new_err("Quaternion: the rotation matrix must have finite elements"));
    }
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m));
    Ok(nalgebra::UnitQuaternion::new_normalize(q.into_inner()))
}

#[pymethods]
#[allow(clippy::wrong_self_convention, clippy::type_complexity)] // Python method names; PyO3 signatures
impl Quaternion {
    #[new]
    #[pyo3(signature = (*args))]
    fn py_new(args: &Bound<'_, PyTuple>) -> PyResult<Self> {
        match args.len() {
            0 => Ok(Quaternion { q: nalgebra::UnitQuaternion::identity() }),
            1 => {
                let a = args.get_item(0)?;
                if let Ok(q) = a.cast::<Quaternion>() {
                    return Ok(*q.borrow());
                }
                if let Some(m) = extract_mat3(&a) {
                    return Ok(Quaternion { q: matrix_quat(m)? });
                }
                Ok(Quaternion { q: extract_quat(&a, "Quaternion")? })
            }
            2 => {
                let (a0, a1) = (args.get_item(0)?, args.get_item(1)?);
                // (axis, angle) or minieigen's other order (angle, axis)
                let (axis, angle) = match a0.extract::<f64>() {
                    Ok(angle) => (a1, angle),
                    Err(_) => {
                        let angle: f64 = a1.extract().map_err(|_| {
                            PyTypeError::new_err(format!(
                                "Quaternion(axis, angle): angle must be a number, got {}",
                                type_name(&a1)
                            ))
                        })?;
                        (a0, angle)
                    }
                };
                let axis = extract_arr::<3>(&axis, "axis")?;
                Ok(Quaternion { q: axis_angle_quat(axis, finite(angle, "angle")?) })
            }
            4 => {
                let mut a = [0.0; 4];
                for (i, x) in a.iter_mut().enumerate() {
                    *x = args.get_item(i)?.extract()?;
                }
                Ok(Quaternion { q: extract_quat(PyTuple::new(args.py(), a)?.as_any(), "Quaternion")? })
            }
            k => Err(PyTypeError::new_err(format!(
                "Quaternion() takes 0, 1 (quaternion or rotation matrix), 2 (axis, angle) or 4 (w, x, y, z) arguments ({k} given)"
            ))),
        }
    }
    #[getter]
    fn w(&self) -> f64 {
        self.q.w
    }
    #[getter]
    fn x(&self) -> f64 {
        self.q.i
    }
    #[getter]
    fn y(&self) -> f64 {
        self.q.j
    }
    #[getter]
    fn z(&self) -> f64 {
        self.q.k
    }
    /// Components in Eigen's storage order (x, y, z, w).
    fn __getitem__(&self, i: isize) -> PyResult<f64> {
        let c = [self.q.i, self.q.j, self.q.k, self.q.w];
        let k = if i < 0 { i + 4 } else { i };
        if (0..4).contains(&k) {
            Ok(c[k as usize])
        } else {
            Err(PyIndexError::new_err("index out of range"))
        }
    }
    fn __len__(&self) -> usize {
        4
    }
    /// (axis, angle) of the rotation.
    #[pyo3(name = "toAxisAngle")]
    fn to_axis_angle(&self) -> (Vector3, f64) {
        match self.q.axis_angle() {
            Some((ax, ang)) => (Vector3 { v: [ax.x, ax.y, ax.z] }, ang),
            None => (Vector3 { v: [1.0, 0.0, 0.0] }, 0.0),
        }
    }
    /// (angle, axis) of the rotation.
    #[pyo3(name = "toAngleAxis")]
    fn to_angle_axis(&self) -> (f64, Vector3) {
        let (ax, ang) = self.to_axis_angle();
        (ang, ax)
    }
    /// Rotation vector: the axis scaled by the angle.
    #[pyo3(name = "toRotationVector")]
    fn to_rotation_vector(&self) -> Vector3 {
        let (ax, ang) = self.to_axis_angle();
        Vector3 { v: [ax.v[0] * ang, ax.v[1] * ang, ax.v[2] * ang] }
    }
    /// The inverse rotation.
    fn conjugate(&self) -> Self {
        Quaternion { q: self.q.inverse() }
    }
    /// The inverse rotation.
    fn inverse(&self) -> Self {
        self.conjugate()
    }
    /// Itself (already normalised).
    fn normalized(&self) -> Self {
        *self
    }
    /// Normalise in place (a no-op: rotations are kept normalised).
    fn normalize(&mut self) {
        self.q = nalgebra::UnitQuaternion::new_normalize(self.q.into_inner());
    }
    /// Norm (1).
    fn norm(&self) -> f64 {
        self.q.norm()
    }
    /// Rotation matrix (a `Matrix3`; `m[i][j]` and `m[i, j]` index it).
    #[pyo3(name = "toRotationMatrix")]
    fn to_rotation_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = self.q.to_rotation_matrix();
        let flat: Vec<f64> = (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).collect();
        make_matrix(py, "Matrix3", &flat)
    }
    /// `self * v`: the vector `v` rotated.
    #[pyo3(name = "Rotate")]
    fn rotate(&self, v: &Bound<'_, PyAny>) -> PyResult<Vector3> {
        let r = self.q * nalgebra::Vector3::from(extract_arr::<3>(v, "v")?);
        Ok(Vector3 { v: [r.x, r.y, r.z] })
    }
    /// Spherical linear interpolation from `self` (t = 0) to `other` (t = 1), along the shorter arc.
    fn slerp(&self, t: f64, other: &Bound<'_, PyAny>) -> PyResult<Self> {
        let t = finite(t, "t")?;
        let a = self.q.into_inner();
        let b = extract_quat(other, "other")?.into_inner();
        let d = a.dot(&b);
        let ad = d.abs();
        let (s0, mut s1) = if ad >= 1.0 - 1e-15 {
            (1.0 - t, t)
        } else {
            let th = ad.acos();
            let s = th.sin();
            (((1.0 - t) * th).sin() / s, (t * th).sin() / s)
        };
        if d < 0.0 {
            s1 = -s1;
        }
        Ok(Quaternion { q: nalgebra::UnitQuaternion::new_normalize(a * s0 + b * s1) })
    }
    /// Angle of the rotation taking `self` to `other` (radians, in [0, π]).
    #[pyo3(name = "angularDistance")]
    fn angular_distance(&self, other: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.q.angle_to(&extract_quat(other, "other")?))
    }
    /// Set to the rotation taking the direction of `u` onto the direction of `v` (in place).
    #[pyo3(name = "setFromTwoVectors")]
    fn set_from_two_vectors(&mut self, u: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let u = nalgebra::Vector3::from(extract_arr::<3>(u, "u")?);
        let v = nalgebra::Vector3::from(extract_arr::<3>(v, "v")?);
        if u.norm() == 0.0 || v.norm() == 0.0 {
            self.q = nalgebra::UnitQuaternion::identity();
            return Ok(());
        }
        self.q = match nalgebra::UnitQuaternion::rotation_between(&u, &v) {
            Some(q) => q,
            None => {
                // opposite directions: half a turn about any axis perpendicular to u
                let mut ax = u.cross(&nalgebra::Vector3::x());
                if ax.norm() < 1e-6 * u.norm() {
                    ax = u.cross(&nalgebra::Vector3::y());
                }
                nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(ax), std::f64::consts::PI)
            }
        };
        Ok(())
    }
    fn __mul__<'py>(&self, py: Python<'py>, o: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(q) = o.cast::<Quaternion>() {
            return Ok(Bound::new(py, Quaternion { q: self.q * q.borrow().q })?.into_any());
        }
        let v = extract_arr::<3>(o, "operand")?;
        let r = self.q * nalgebra::Vector3::from(v);
        Ok(Bound::new(py, Vector3 { v: [r.x, r.y, r.z] })?.into_any())
    }
    fn __eq__(&self, o: &Bound<'_, PyAny>) -> bool {
        o.cast::<Quaternion>().map(|q| q.borrow().q == self.q).unwrap_or(false)
    }
    fn __ne__(&self, o: &Bound<'_, PyAny>) -> bool {
        !self.__eq__(o)
    }
    fn __repr__(&self) -> String {
        if !self.q.coords.iter().all(|x| x.is_finite()) {
            return format!("Quaternion(w={}, x={}, y={}, z={})", self.q.w, self.q.i, self.q.j, self.q.k);
        }
        let (ax, ang) = self.to_axis_angle();
        format!("Quaternion(({},{},{}),{})", num_repr(ax.v[0]), num_repr(ax.v[1]), num_repr(ax.v[2]), num_repr(ang))
    }
    /// Exact (w, x, y, z) for unpickling (no renormalisation).
    #[staticmethod]
    fn _from_wxyz(w: f64, x: f64, y: f64, z: f64) -> PyResult<Self> {
        let q = nalgebra::Quaternion::new(w, x, y, z);
        let n = q.norm();
        if !(n.is_finite() && (n - 1.0).abs() < 1e-9) {
            return Err(PyValueError::new_err("Quaternion: not a unit quaternion"));
        }
        Ok(Quaternion { q: nalgebra::UnitQuaternion::new_unchecked(q) })
    }
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (f64, f64, f64, f64))> {
        Ok((py.get_type::<Quaternion>().getattr("_from_wxyz")?, (self.q.w, self.q.i, self.q.j, self.q.k)))
    }
    /// The identity rotation.
    #[classattr]
    #[allow(non_snake_case)]
    fn Identity(py: Python<'_>) -> PyResult<ClassConst> {
        class_const(py, Quaternion { q: nalgebra::UnitQuaternion::identity() })
    }
}

/// A number argument named `what` (`TypeError` naming it for anything else; bools refused).
pub fn arg_f64(v: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err(format!("{what} must be a number, got bool")));
    }
    v.extract::<f64>().map_err(|_| PyTypeError::new_err(format!("{what} must be a number, got {}", type_name(v))))
}

/// A bool argument named `what`: True/False (numpy's too) or the integers 0 and 1, as SudoDEM
/// scripts write them.
pub fn arg_bool(v: &Bound<'_, PyAny>, what: &str) -> PyResult<bool> {
    if let Ok(b) = v.extract::<bool>() {
        return Ok(b);
    }
    if type_name(v) == "bool_" {
        return v.is_truthy();
    }
    if !v.is_instance_of::<pyo3::types::PyFloat>() {
        if let Ok(i) = v.extract::<i64>() {
            if i == 0 || i == 1 {
                return Ok(i == 1);
            }
        }
    }
    Err(PyTypeError::new_err(format!("{what} must be True or False (or 0/1), got {} {}", type_name(v), short_repr(v))))
}

/// An integer argument named `what` in `[lo, hi]`.
pub fn arg_int(v: &Bound<'_, PyAny>, what: &str, lo: i64, hi: i64) -> PyResult<i64> {
    if v.is_instance_of::<pyo3::types::PyBool>() || v.is_instance_of::<pyo3::types::PyFloat>() {
        return Err(PyTypeError::new_err(format!("{what} must be an integer, got {}", type_name(v))));
    }
    let big: PyResult<i128> = v.extract::<i128>();
    match big {
        Ok(i) if (lo as i128..=hi as i128).contains(&i) => Ok(i as i64),
        Ok(i) => Err(PyValueError::new_err(format!("{what} = {i} is out of range: must be in [{lo}, {hi}]"))),
        Err(_) if v.hasattr("__index__").unwrap_or(false) => {
            Err(PyValueError::new_err(format!("{what} = {} is out of range: must be in [{lo}, {hi}]", short_repr(v))))
        }
        Err(_) => {
            Err(PyTypeError::new_err(format!("{what} must be an integer, got {} {}", type_name(v), short_repr(v))))
        }
    }
}

fn short_repr(v: &Bound<'_, PyAny>) -> String {
    let r = v.repr().map(|r| r.to_string()).unwrap_or_default();
    if r.chars().count() > 60 {
        r.chars().take(57).collect::<String>() + "..."
    } else {
        r
    }
}

/// A file-name argument named `what`: a str or an `os.PathLike` (bytes are refused: names are text).
pub fn arg_path(v: &Bound<'_, PyAny>, what: &str) -> PyResult<std::path::PathBuf> {
    if v.is_instance_of::<pyo3::types::PyBytes>() {
        return Err(PyTypeError::new_err(format!("{what} must be a file name (str or os.PathLike), got bytes")));
    }
    v.extract::<std::path::PathBuf>().map_err(|_| {
        PyTypeError::new_err(format!("{what} must be a file name (str or os.PathLike), got {}", type_name(v)))
    })
}
