namespace tidalfrag::pipeline {}
