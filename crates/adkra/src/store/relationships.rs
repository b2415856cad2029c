//! Relationships between the attributes of an action (the paper's master and
//! slave attributes, Figure 13), which the refinement rules read to decide
//! which bound to refine when several attributes are anomalous.

use super::db::{params, Db, Row};
use super::knowledge::next_id;
use super::{canonical_action, require_text, ExperienceStore, RelationshipId, Result, StoreError};

/// A relationship between two attributes of one action.
#[derive(Debug, Clone, PartialEq)]
pub struct RelationshipSpec {
    /// The action.
    pub action: String,
    /// The attribute that drives the other (e.g. distance).
    pub master: String,
    /// The attribute that follows it and is the one refined (e.g. angle).
    pub slave: String,
    /// What kind of relationship (`inverse`, `linear`, ...); the refinement
    /// rules give the kinds their meaning.
    pub kind: String,
    /// Kind-specific parameters, such as learned coefficients.
    pub params: serde_json::Value,
}

/// A stored relationship.
#[derive(Debug, Clone, PartialEq)]
pub struct Relationship {
    /// Its id.
    pub id: RelationshipId,
    /// The relationship.
    pub spec: RelationshipSpec,
}

impl ExperienceStore {
    #[cfg(test)]
    /// Stores a new relationship; the same (action, master, slave, kind) twice is an error.
    pub(crate) fn add_relationship(&mut self, spec: &RelationshipSpec) -> Result<RelationshipId> {
        let transaction = self.write_transaction()?;
        let id = add_relationship_in(&transaction, spec)?;
        transaction.commit()?;
        Ok(id)
    }

    /// Relationships, of one action or of all, in id order.
    pub fn relationships(&self, action: Option<&str>) -> Result<Vec<Relationship>> {
        let action = action.map(canonical_action).transpose()?;
        let rows = self.conn.query(
            "SELECT id, action, master, slave, kind, params FROM relationships
             WHERE CAST(?1 AS TEXT) IS NULL OR action = ?1 ORDER BY id",
            params![action],
            relationship_row,
        )?;
        rows.into_iter().collect()
    }

    #[cfg(test)]
    /// Replaces a relationship.
    pub(crate) fn update_relationship(
        &mut self,
        id: RelationshipId,
        spec: &RelationshipSpec,
    ) -> Result<()> {
        let spec = canonical_spec(spec)?;
        let transaction = self.write_transaction()?;
        let exists: Option<i64> = transaction.query_opt(
            "SELECT id FROM relationships WHERE id = ?1",
            params![id.0],
            |row| row.get(0),
        )?;
        exists.ok_or(StoreError::UnknownRelationship(id))?;
        let clash: Option<i64> = transaction.query_opt(
            "SELECT id FROM relationships
                 WHERE action = ?1 AND master = ?2 AND slave = ?3 AND kind = ?4 AND id != ?5",
            params![&spec.action, &spec.master, &spec.slave, &spec.kind, id.0],
            |row| row.get(0),
        )?;
        if clash.is_some() {
            return Err(duplicate(spec));
        }
        transaction.execute(
            "UPDATE relationships SET action = ?1, master = ?2, slave = ?3, kind = ?4, params = ?5 WHERE id = ?6",
            params![&spec.action, &spec.master, &spec.slave, &spec.kind, spec.params.to_string(), id.0],
        )?;
        transaction.commit()?;
        Ok(())
    }

    #[cfg(test)]
    /// Deletes a relationship.
    pub(crate) fn delete_relationship(&mut self, id: RelationshipId) -> Result<()> {
        let transaction = self.write_transaction()?;
        let n_deleted =
            transaction.execute("DELETE FROM relationships WHERE id = ?1", params![id.0])?;
        if n_deleted == 0 {
            return Err(StoreError::UnknownRelationship(id));
        }
        transaction.commit()?;
        Ok(())
    }
}

pub(super) fn add_relationship_in(
    transaction: &Db,
    spec: &RelationshipSpec,
) -> Result<RelationshipId> {
    let spec = canonical_spec(spec)?;
    let existing: Option<i64> = transaction.query_opt(
        "SELECT id FROM relationships WHERE action = ?1 AND master = ?2 AND slave = ?3 AND kind = ?4",
        params![&spec.action, &spec.master, &spec.slave, &spec.kind],
        |row| row.get(0),
    )?;
    if existing.is_some() {
        return Err(duplicate(spec));
    }
    let id = next_id(transaction, "relationships")?;
    transaction.execute(
        "INSERT INTO relationships (id, action, master, slave, kind, params) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
        params![id, &spec.action, &spec.master, &spec.slave, &spec.kind, spec.params.to_string()],
    )?;
    Ok(RelationshipId(id))
}

/// The relationship as the store keeps it (the engine mirrors the table).
pub(crate) fn canonical_spec(spec: &RelationshipSpec) -> Result<RelationshipSpec> {
    Ok(RelationshipSpec {
        action: canonical_action(&spec.action)?,
        master: require_text("master attribute", &spec.master)?,
        slave: require_text("slave attribute", &spec.slave)?,
        kind: require_text("relationship kind", &spec.kind)?,
        params: spec.params.clone(),
    })
}

fn duplicate(spec: RelationshipSpec) -> StoreError {
    StoreError::DuplicateRelationship {
        action: spec.action,
        master: spec.master,
        slave: spec.slave,
        kind: spec.kind,
    }
}

fn relationship_row(row: &Row) -> Result<Result<Relationship>> {
    let id = RelationshipId(row.get(0)?);
    let params_json: String = row.get(5)?;
    let params = match serde_json::from_str(&params_json) {
        Ok(params) => params,
        Err(err) => {
            let message = format!("parameters of relationship {id} are not JSON: {err}");
            return Ok(Err(StoreError::InvalidData(message)));
        }
    };
    let spec = RelationshipSpec {
        action: row.get(1)?,
        master: row.get(2)?,
        slave: row.get(3)?,
        kind: row.get(4)?,
        params,
    };
    Ok(Ok(Relationship { id, spec }))
}
