//! Typed-handle asset stores: meshes and materials live once in a resource and entities point at
//! them with a small `Copy` handle.

use std::fmt;
use std::marker::PhantomData;

use bevy_ecs::resource::Resource;

/// Index of an asset in its `Assets<T>` store. Only `Assets::add` makes one, so a handle is always
/// valid for the store that issued it.
pub struct Handle<T> {
    index: u32,
    marker: PhantomData<fn() -> T>,
}

impl<T> Handle<T> {
    pub fn index(self) -> usize {
        self.index as usize
    }
}

impl<T> Clone for Handle<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Handle<T> {}
impl<T> PartialEq for Handle<T> {
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
    }
}
impl<T> Eq for Handle<T> {}
impl<T> std::hash::Hash for Handle<T> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.index.hash(state);
    }
}
impl<T> fmt::Debug for Handle<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Handle<{}>({})", std::any::type_name::<T>().rsplit("::").next().unwrap_or("?"), self.index)
    }
}

/// A store of assets of one type, addressed by `Handle<T>`.
#[derive(Resource, Debug)]
pub struct Assets<T: Send + Sync + 'static> {
    items: Vec<T>,
}

impl<T: Send + Sync + 'static> Default for Assets<T> {
    fn default() -> Self {
        Assets { items: Vec::new() }
    }
}

impl<T: Send + Sync + 'static> Assets<T> {
    pub fn add(&mut self, item: T) -> Handle<T> {
        let index = u32::try_from(self.items.len()).expect("fewer than 2^32 assets");
        self.items.push(item);
        Handle { index, marker: PhantomData }
    }

    pub fn get(&self, handle: Handle<T>) -> &T {
        &self.items[handle.index()]
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = (Handle<T>, &T)> {
        self.items.iter().enumerate().map(|(i, item)| (Handle { index: i as u32, marker: PhantomData }, item))
    }
}
