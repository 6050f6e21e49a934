//! Where the app keeps its state between sessions: the browser's local storage on the web, a JSON
//! file in the user's configuration folder natively. (eframe's own persistence would bring in RON
//! and serde impls for all of egui: a fifth of a megabyte of wasm for a single JSON string.)

/// The key (web) and file stem (native) of the saved state.
pub const KEY: &str = "tirelab_state";

/// The saved state, if any.
pub fn load() -> Option<String> {
    imp::load()
}

/// Save `text`; returns a sentence when that failed.
pub fn save(text: &str) -> Result<(), String> {
    imp::save(text)
}

/// Forget the saved state.
pub fn clear() {
    imp::clear();
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use super::KEY;

    fn storage() -> Option<web_sys::Storage> {
        web_sys::window()?.local_storage().ok()?
    }

    pub fn load() -> Option<String> {
        storage()?.get_item(KEY).ok()?
    }

    pub fn save(text: &str) -> Result<(), String> {
        let s = storage().ok_or("the browser's local storage is unavailable")?;
        s.set_item(KEY, text)
            .map_err(|_| "the browser refused to store the state (storage full?)".to_string())
    }

    pub fn clear() {
        if let Some(s) = storage() {
            let _ = s.remove_item(KEY);
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use std::path::PathBuf;

    use super::KEY;

    /// `$TIRELAB_STATE_DIR`, else `$XDG_CONFIG_HOME/tirelab`, else `~/.config/tirelab`.
    fn path() -> Option<PathBuf> {
        let dir = std::env::var_os("TIRELAB_STATE_DIR")
            .map(PathBuf::from)
            .or_else(|| {
                std::env::var_os("XDG_CONFIG_HOME").map(|d| PathBuf::from(d).join("tirelab"))
            })
            .or_else(|| {
                std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config").join("tirelab"))
            })?;
        Some(dir.join(format!("{KEY}.json")))
    }

    pub fn load() -> Option<String> {
        std::fs::read_to_string(path()?).ok()
    }

    pub fn save(text: &str) -> Result<(), String> {
        let path = path().ok_or("no home folder to save the state in")?;
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
        // write then rename, so a crash never leaves half a file
        let tmp = path.with_extension("json.tmp");
        std::fs::write(&tmp, text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, &path).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }

    pub fn clear() {
        if let Some(p) = path() {
            let _ = std::fs::remove_file(p);
        }
    }
}
