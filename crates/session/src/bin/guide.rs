//! Writes the teacher's guide (see `carausius_session::guide`) to standard output.

fn main() {
    print!("{}", carausius_session::guide::html("./"));
}
