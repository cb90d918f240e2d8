//! Equality of values behind a trait object (a seed's optional terms, its
//! planform kind): what lets two seeds be compared whole, for every type
//! that derives `PartialEq` (nothing to write for it).

use std::any::Any;

/// A value that can say whether another, of any type, is the same.
pub trait Comparable {
    /// The value as `Any`.
    fn as_any(&self) -> &dyn Any;
    /// Whether `other` is of the same type, with the same data.
    fn same(&self, other: &dyn Any) -> bool;
}

impl<T: PartialEq + 'static> Comparable for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn same(&self, other: &dyn Any) -> bool {
        other.downcast_ref::<T>() == Some(self)
    }
}
