//! Typed-handle asset stores: meshes, materials and textures live once in a resource and entities
//! point at them with a small `Copy` handle; each item keeps its source and when it last changed.

use std::fmt;
use std::marker::PhantomData;
use std::path::PathBuf;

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

/// Where an asset came from: what a later upload, modifier or exporter reports and re-reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AssetSource {
    /// Read from this file.
    File(PathBuf),
    /// Made from a scene's description (a primitive's parameters, a material's name).
    Description(String),
    /// Made by code (a test, a generator) with no description.
    Generated,
}

impl fmt::Display for AssetSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AssetSource::File(path) => write!(f, "{}", path.display()),
            AssetSource::Description(d) => f.write_str(d),
            AssetSource::Generated => f.write_str("generated"),
        }
    }
}

#[derive(Clone, Debug)]
struct Entry<T> {
    item: T,
    source: AssetSource,
    /// The store's change tick when the item was added or last taken mutably.
    changed: u64,
}

/// A store of assets of one type, addressed by `Handle<T>`, with per-item change detection: each
/// addition or mutable access stamps the item with a new tick, so a consumer that remembers
/// `change_tick()` after catching up asks `changed_since` for exactly what it must redo.
#[derive(Resource, Debug, Clone)]
pub struct Assets<T: Send + Sync + 'static> {
    entries: Vec<Entry<T>>,
    tick: u64,
}

impl<T: Send + Sync + 'static> Default for Assets<T> {
    fn default() -> Self {
        Assets { entries: Vec::new(), tick: 0 }
    }
}

impl<T: Send + Sync + 'static> Assets<T> {
    /// Adds an item made by code.
    pub fn add(&mut self, item: T) -> Handle<T> {
        self.add_from(item, AssetSource::Generated)
    }

    /// Adds an item with where it came from.
    pub fn add_from(&mut self, item: T, source: AssetSource) -> Handle<T> {
        let index = u32::try_from(self.entries.len()).expect("fewer than 2^32 assets");
        self.tick += 1;
        self.entries.push(Entry { item, source, changed: self.tick });
        Handle { index, marker: PhantomData }
    }

    /// The handle of the `index`-th item added (`Handle::index`'s inverse), if there is one.
    pub fn handle_at(&self, index: usize) -> Option<Handle<T>> {
        (index < self.entries.len()).then_some(Handle { index: index as u32, marker: PhantomData })
    }

    pub fn get(&self, handle: Handle<T>) -> &T {
        &self.entries[handle.index()].item
    }

    /// The item, to change: it counts as changed from now.
    pub fn get_mut(&mut self, handle: Handle<T>) -> &mut T {
        self.tick += 1;
        let entry = &mut self.entries[handle.index()];
        entry.changed = self.tick;
        &mut entry.item
    }

    pub fn source(&self, handle: Handle<T>) -> &AssetSource {
        &self.entries[handle.index()].source
    }

    /// The tick of the latest change; items changed after a consumer read it have larger ticks.
    pub fn change_tick(&self) -> u64 {
        self.tick
    }

    /// The tick at which `handle`'s item was added or last changed.
    pub fn changed_at(&self, handle: Handle<T>) -> u64 {
        self.entries[handle.index()].changed
    }

    /// Items added or changed after `tick`.
    pub fn changed_since(&self, tick: u64) -> impl Iterator<Item = Handle<T>> + '_ {
        self.iter().filter(move |(h, _)| self.changed_at(*h) > tick).map(|(h, _)| h)
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = (Handle<T>, &T)> {
        self.entries.iter().enumerate().map(|(i, e)| (Handle { index: i as u32, marker: PhantomData }, &e.item))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_are_seen_once_per_consumer() {
        let mut store: Assets<u32> = Assets::default();
        let a = store.add(1);
        let b = store.add_from(2, AssetSource::File("b.ply".into()));
        let seen = store.change_tick();
        assert_eq!(store.changed_since(0).count(), 2);
        assert_eq!(store.changed_since(seen).count(), 0);
        *store.get_mut(b) += 1;
        assert_eq!(store.changed_since(seen).collect::<Vec<_>>(), [b]);
        assert_eq!(*store.get(b), 3);
        assert_eq!(store.source(a), &AssetSource::Generated);
        assert_eq!(store.source(b).to_string(), "b.ply");
    }
}
