//! Small helpers over the page's DOM.

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Document, HtmlElement, HtmlInputElement, HtmlSelectElement};

pub fn element<T: JsCast>(doc: &Document, id: &str) -> Option<T> {
    doc.get_element_by_id(id)?.dyn_into::<T>().ok()
}

pub fn input(doc: &Document, id: &str) -> Option<HtmlInputElement> {
    element(doc, id)
}

/// The number in input `id`, or `None` when it is empty or not a number.
pub fn number(doc: &Document, id: &str) -> Option<f64> {
    input(doc, id)
        .map(|i| i.value_as_number())
        .filter(|v| v.is_finite())
}

pub fn set_number(doc: &Document, id: &str, v: f64) {
    if let Some(i) = input(doc, id) {
        i.set_value_as_number(v);
    }
}

pub fn set_disabled(doc: &Document, id: &str, disabled: bool) {
    if let Some(i) = input(doc, id) {
        i.set_disabled(disabled);
    }
}

pub fn checked(doc: &Document, id: &str) -> bool {
    input(doc, id).is_none_or(|i| i.checked())
}

pub fn set_checked(doc: &Document, id: &str, on: bool) {
    if let Some(i) = input(doc, id) {
        i.set_checked(on);
    }
}

pub fn select_value(doc: &Document, id: &str) -> String {
    element::<HtmlSelectElement>(doc, id).map_or_else(String::new, |s| s.value())
}

pub fn set_select(doc: &Document, id: &str, value: &str) {
    if let Some(s) = element::<HtmlSelectElement>(doc, id) {
        s.set_value(value);
    }
}

pub fn set_text(doc: &Document, id: &str, text: &str) {
    if let Some(e) = doc.get_element_by_id(id) {
        e.set_text_content(Some(text));
    }
}

pub fn show(doc: &Document, id: &str, visible: bool) {
    if let Some(e) = element::<HtmlElement>(doc, id) {
        e.set_hidden(!visible);
    }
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

/// Shows the figure `svg` in plot `id`, as the plot crate made it (its width floor, its white
/// ground the page's CSS replaces). The plot element is the image (its role, name and text
/// alternative are in the page), so the drawing inside it is presentational.
/// Writes a plot's SVG. A plot wider than its box (a phone) scrolls sideways; drawn first, or
/// left at its right end, where its time axis ends now, it is kept there.
pub fn set_plot(doc: &Document, id: &str, svg: &str) {
    if let Some(e) = doc.get_element_by_id(id) {
        let first = e.child_element_count() == 0;
        let at_end = e.scroll_left() + e.client_width() >= e.scroll_width() - 2;
        e.set_inner_html(svg);
        if first || at_end {
            e.set_scroll_left(e.scroll_width());
        }
    }
}
