//! Parameter identification: Yeoh (Eq. 29-32), Prony series (Eq. 33-39).
