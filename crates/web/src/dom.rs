//! The document: a [`PageView`]'s properties written to its elements, and small helpers.

use carausius_session::page::{Prop, Value};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Document, HtmlElement, HtmlInputElement};

pub fn element<T: JsCast>(doc: &Document, id: &str) -> Option<T> {
    doc.get_element_by_id(id)?.dyn_into::<T>().ok()
}

/// Writes property `prop` of element `id` (the body for `Prop::Class`).
pub fn write(doc: &Document, id: &str, prop: Prop, value: &Value) {
    let e = match prop {
        Prop::Class(_) => doc.body().map(Into::into),
        _ => doc.get_element_by_id(id),
    };
    let Some(e) = e else { return };
    let set = |name: &str, v: JsValue| {
        let _ = js_sys::Reflect::set(&e, &name.into(), &v);
    };
    let flag = value.bool().unwrap_or(false);
    let text = value.text().unwrap_or("");
    match prop {
        Prop::Text => e.set_text_content(Some(text)),
        Prop::Hidden => set("hidden", flag.into()),
        Prop::Checked => set("checked", flag.into()),
        Prop::Disabled => set("disabled", flag.into()),
        Prop::Value => match (value.number(), e.dyn_ref::<HtmlInputElement>()) {
            (Some(v), Some(i)) => i.set_value_as_number(v),
            _ => set("value", text.into()),
        },
        Prop::Attr(name) => {
            let _ = e.set_attribute(name, text);
        }
        Prop::Class(name) => {
            let _ = e.class_list().toggle_with_force(name, flag);
        }
        Prop::CloseOn => set("open", false.into()),
        Prop::Transform => {
            if let Some(h) = e.dyn_ref::<HtmlElement>() {
                let _ = h.style().set_property("transform", text);
            }
        }
        Prop::Plot => {
            // A plot wider than its box (a phone) scrolls sideways; drawn first, or left at its
            // right end, where its time axis ends now, it is kept there.
            let first = e.child_element_count() == 0;
            let at_end = e.scroll_left() + e.client_width() >= e.scroll_width() - 2;
            e.set_inner_html(text);
            if first || at_end {
                e.set_scroll_left(e.scroll_width());
            }
        }
    }
}

/// Calls `window.carausiusSound[name](arg)` (`web/sound.js`); false where it is missing.
pub fn sound(name: &str, arg: &JsValue) -> bool {
    let Some(sound) =
        web_sys::window().and_then(|w| js_sys::Reflect::get(&w, &"carausiusSound".into()).ok())
    else {
        return false;
    };
    js_sys::Reflect::get(&sound, &name.into())
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .is_some_and(|f| f.call1(&sound, arg).is_ok())
}

/// Offers `contents` as a file download named `name`.
pub fn download(doc: &Document, name: &str, mime: &str, contents: &str) -> Result<(), JsValue> {
    let parts = js_sys::Array::of1(&JsValue::from_str(contents));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    download_url(doc, name, &url)?;
    web_sys::Url::revoke_object_url(&url)?;
    Ok(())
}

/// Offers the resource at `url` (an object or data URL) as a download named `name`.
pub fn download_url(doc: &Document, name: &str, url: &str) -> Result<(), JsValue> {
    let a: web_sys::HtmlAnchorElement = doc.create_element("a")?.dyn_into()?;
    a.set_href(url);
    a.set_download(name);
    a.click();
    Ok(())
}

/// Appends to element `id` a child `tag` with these attributes and `html`, the page's own
/// text, as its content.
pub fn append(doc: &Document, id: &str, tag: &str, attrs: &[(&str, &str)], html: &str) {
    if let (Some(parent), Ok(e)) = (doc.get_element_by_id(id), doc.create_element(tag)) {
        for (name, value) in attrs {
            let _ = e.set_attribute(name, value);
        }
        e.set_inner_html(html);
        let _ = parent.append_child(&e);
    }
}
